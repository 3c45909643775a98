hbmpc_unit_test(scenario_test SOURCES scenario_test.cc LIBS hbmpc_scenario hbmpc_model)
target_compile_definitions(scenario_test PRIVATE HBMPC_SCENARIOS_DIR="${PROJECT_SOURCE_DIR}/scenarios")
