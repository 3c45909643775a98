hbmpc_unit_test(episode_test SOURCES episode_test.cc LIBS hbmpc_task_manager_core hbmpc_model)
hbmpc_unit_test(walk_schedule_test SOURCES walk_schedule_test.cc LIBS hbmpc_task_manager_core)
hbmpc_unit_test(checkpoint_test SOURCES checkpoint_test.cc LIBS hbmpc_task_manager)
hbmpc_unit_test(disturbance_tally_test SOURCES disturbance_tally_test.cc LIBS hbmpc_task_manager)
hbmpc_unit_test(planner_process_test SOURCES planner_process_test.cc LIBS hbmpc_task_manager_core)
hbmpc_scenario_test(state_source_scenario_test SOURCES state_source_scenario_test.cc
                    LIBS hbmpc_bus hbmpc_sim hbmpc_scenario_support nlohmann_json::nlohmann_json
                    TIMEOUT 120)
add_dependencies(state_source_scenario_test task_manager)
