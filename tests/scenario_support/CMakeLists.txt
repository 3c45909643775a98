# Support for scenario tests: the build's executables as child processes, waiting on a bus.
add_library(hbmpc_scenario_support INTERFACE)
target_include_directories(hbmpc_scenario_support INTERFACE ${PROJECT_SOURCE_DIR})
target_link_libraries(hbmpc_scenario_support INTERFACE hbmpc_launcher_core)
target_compile_definitions(hbmpc_scenario_support INTERFACE HBMPC_BIN_DIR="${PROJECT_BINARY_DIR}/bin")
