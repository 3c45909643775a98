# Reliability scenarios (issue 8): processes killed and restarted mid-episode, and bad
# configurations, each against real processes on a private bus.
hbmpc_scenario_test(process_loss_test SOURCES process_loss_test.cc
                    LIBS hbmpc_bus hbmpc_scenario_support nlohmann_json::nlohmann_json TIMEOUT 180)
add_dependencies(process_loss_test hbmpc sim_server mpc_server task_manager scripted_planner)

hbmpc_scenario_test(bad_config_test SOURCES bad_config_test.cc
                    LIBS hbmpc_scenario_support TIMEOUT 120)
target_compile_definitions(bad_config_test PRIVATE HBMPC_ASSETS_DIR="${HBMPC_ASSETS_DIR}")
add_dependencies(bad_config_test hbmpc sim_server mpc_server task_manager scripted_planner)

hbmpc_scenario_test(task_manager_restart_test SOURCES task_manager_restart_test.cc
                    LIBS hbmpc_bus hbmpc_scenario_support nlohmann_json::nlohmann_json TIMEOUT 300)
add_dependencies(task_manager_restart_test sim_server task_manager mpc_server)

hbmpc_scenario_test(planner_swap_test SOURCES planner_swap_test.cc
                    LIBS hbmpc_logger hbmpc_scenario_support nlohmann_json::nlohmann_json TIMEOUT 240)
add_dependencies(planner_swap_test logger sim_server mpc_server task_manager)

hbmpc_scenario_test(divergence_test SOURCES divergence_test.cc
                    LIBS hbmpc_logger hbmpc_model hbmpc_scenario_support nlohmann_json::nlohmann_json
                    TIMEOUT 180)
add_dependencies(divergence_test hbmpc logger sim_server task_manager scripted_planner)

hbmpc_scenario_test(logger_restart_test SOURCES logger_restart_test.cc
                    LIBS hbmpc_logger hbmpc_scenario_support nlohmann_json::nlohmann_json
                    TIMEOUT 180)
add_dependencies(logger_restart_test logger sim_server task_manager scripted_planner)

hbmpc_scenario_test(hostile_input_test SOURCES hostile_input_test.cc
                    LIBS hbmpc_bus hbmpc_model hbmpc_scenario_support TIMEOUT 300)
add_dependencies(hostile_input_test logger sim_server mpc_server task_manager viewer)

hbmpc_scenario_test(message_loss_test SOURCES message_loss_test.cc
                    LIBS hbmpc_bus hbmpc_scenario_support nlohmann_json::nlohmann_json TIMEOUT 300)
add_dependencies(message_loss_test lossy_relay sim_server mpc_server task_manager)
