# Tests for disturbances/.
hbmpc_unit_test(disturbances_test SOURCES schedule_test.cc message_test.cc spec_json_test.cc
                LIBS hbmpc_disturbances hbmpc_model hbmpc_wire hbmpc_plan_test_models)

hbmpc_scenario_test(disturbance_scenario_test SOURCES disturbance_scenario_test.cc
                    LIBS hbmpc_scenario_support hbmpc_logger hbmpc_disturbances hbmpc_model
                         nlohmann_json::nlohmann_json
                    TIMEOUT 600)
add_dependencies(disturbance_scenario_test hbmpc mpc_server sim_server task_manager logger)
