# Benchmarks: JSON reports with ratios measured side by side in one run (never timed unit tests).
add_executable(sim_bench sim_bench.cc)
target_link_libraries(sim_bench PRIVATE hbmpc_model hbmpc_bus hbmpc_scenario_support
                                        nlohmann_json::nlohmann_json CLI11::CLI11 spdlog::spdlog)
add_dependencies(sim_bench sim_server scripted_planner)
hbmpc_strict(sim_bench)

add_executable(planner_bench planner_bench.cc)
target_link_libraries(planner_bench PRIVATE hbmpc_mpc_server hbmpc_costs hbmpc_model
                                            hbmpc_scenario nlohmann_json::nlohmann_json CLI11::CLI11
                                            spdlog::spdlog)
target_compile_definitions(planner_bench PRIVATE HBMPC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
hbmpc_strict(planner_bench)

# Run inside scripts/private-bus: scripts/private-bus build/bin/logger_bench [--sim-seconds 60]
add_executable(logger_bench logger_bench.cc)
target_link_libraries(logger_bench PRIVATE hbmpc_logger hbmpc_bus hbmpc_scenario_support
                                           nlohmann_json::nlohmann_json CLI11::CLI11 spdlog::spdlog)
target_compile_definitions(logger_bench PRIVATE HBMPC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(logger_bench logger hbmpc sim_server task_manager scripted_planner)
hbmpc_strict(logger_bench)

# build/bin/estimator_bench [--out FILE]: the state estimator's cost per update (no bus).
add_executable(estimator_bench estimator_bench.cc)
target_link_libraries(estimator_bench PRIVATE hbmpc_state_estimator_node hbmpc_model
                                              nlohmann_json::nlohmann_json CLI11::CLI11)
target_include_directories(estimator_bench PRIVATE ${PROJECT_SOURCE_DIR})
hbmpc_strict(estimator_bench)
