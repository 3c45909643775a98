# Support for scenario tests: child processes, and a bus probe that records what the system says.
add_library(hbmpc_scenario_support process.cc)
target_include_directories(hbmpc_scenario_support PUBLIC ${PROJECT_SOURCE_DIR})
target_compile_definitions(hbmpc_scenario_support PUBLIC HBMPC_BIN_DIR="${PROJECT_BINARY_DIR}/bin")
hbmpc_strict(hbmpc_scenario_support)
