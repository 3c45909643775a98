hbmpc_unit_test(scenario_test SOURCES scenario_test.cc LIBS hbmpc_launcher)
target_compile_definitions(scenario_test PRIVATE HBMPC_SCENARIOS_DIR="${PROJECT_SOURCE_DIR}/scenarios")

hbmpc_scenario_test(run_scenario_test SOURCES run_scenario_test.cc
                    LIBS hbmpc_scenario_support nlohmann_json::nlohmann_json TIMEOUT 600)
add_dependencies(run_scenario_test hbmpc mpc_server sim_server task_manager scripted_planner)
