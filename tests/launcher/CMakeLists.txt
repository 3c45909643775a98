hbmpc_scenario_test(run_scenario_test SOURCES run_scenario_test.cc
                    LIBS hbmpc_scenario_support nlohmann_json::nlohmann_json TIMEOUT 600)
add_dependencies(run_scenario_test hbmpc mpc_server sim_server task_manager scripted_planner logger)

hbmpc_unit_test(campaign_test SOURCES campaign_test.cc LIBS hbmpc_campaign)
hbmpc_unit_test(eval_report_test SOURCES eval_report_test.cc LIBS hbmpc_campaign)
hbmpc_scenario_test(eval_test SOURCES eval_test.cc LIBS hbmpc_scenario_support hbmpc_campaign
                    TIMEOUT 900)
target_compile_definitions(eval_test PRIVATE HBMPC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(eval_test hbmpc hbmpc_eval mpc_server sim_server task_manager scripted_planner
                 viewer)

hbmpc_scenario_test(walk_schedule_scenario_test SOURCES walk_schedule_scenario_test.cc
                    LIBS hbmpc_scenario_support hbmpc_logger nlohmann_json::nlohmann_json TIMEOUT 300)
add_dependencies(walk_schedule_scenario_test hbmpc mpc_server sim_server task_manager logger)

hbmpc_scenario_test(system_scenario_test SOURCES system_scenario_test.cc
                    LIBS hbmpc_scenario_support hbmpc_logger hbmpc_model nlohmann_json::nlohmann_json
                    TIMEOUT 600)
add_dependencies(system_scenario_test hbmpc mpc_server sim_server task_manager scripted_planner
                 logger)

hbmpc_unit_test(run_commands_test SOURCES run_commands_test.cc LIBS hbmpc_launcher)

hbmpc_scenario_test(plant_scenario_test SOURCES plant_scenario_test.cc
                    LIBS hbmpc_scenario_support hbmpc_logger hbmpc_model nlohmann_json::nlohmann_json
                    TIMEOUT 600)
add_dependencies(plant_scenario_test hbmpc mpc_server sim_server task_manager logger)
