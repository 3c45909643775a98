# Tests for state_estimator/.
hbmpc_unit_test(imu_filter_test SOURCES imu_filter_test.cc LIBS hbmpc_state_estimator)
hbmpc_unit_test(estimator_mujoco_test SOURCES estimator_mujoco_test.cc
                LIBS hbmpc_state_estimator hbmpc_model hbmpc_msgs)
hbmpc_unit_test(estimator_node_test SOURCES estimator_node_test.cc
                LIBS hbmpc_state_estimator_node hbmpc_model)
hbmpc_scenario_test(estimator_scenario_test SOURCES estimator_scenario_test.cc
                    LIBS hbmpc_state_estimator hbmpc_bus hbmpc_model hbmpc_scenario_support
                    TIMEOUT 120)
add_dependencies(estimator_scenario_test state_estimator)
hbmpc_unit_test(contact_detector_test SOURCES contact_detector_test.cc LIBS hbmpc_state_estimator)
hbmpc_scenario_test(estimator_run_scenario_test SOURCES estimator_run_scenario_test.cc
                    LIBS hbmpc_scenario_support nlohmann_json::nlohmann_json TIMEOUT 300)
add_dependencies(estimator_run_scenario_test hbmpc mpc_server sim_server task_manager logger
                 state_estimator)
