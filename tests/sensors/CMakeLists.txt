# Tests for sensors/ (the readings and the noise model) and state/sensors_check.h.
hbmpc_unit_test(sensors_test SOURCES sensors_test.cc
                LIBS hbmpc_sensors hbmpc_model hbmpc_plan_test_models)
hbmpc_unit_test(sensor_noise_test SOURCES sensor_noise_test.cc
                LIBS hbmpc_sensors hbmpc_state hbmpc_model)

hbmpc_scenario_test(sensors_scenario_test SOURCES sensors_scenario_test.cc
                    LIBS hbmpc_scenario_support hbmpc_logger hbmpc_model hbmpc_sensors
                         nlohmann_json::nlohmann_json
                    TIMEOUT 600)
add_dependencies(sensors_scenario_test hbmpc mpc_server sim_server task_manager logger)
