# hbmpc_sim: the physics core (no transport) and the LCM loop; sim_server: the process.
add_library(hbmpc_sim latency_histogram.cc simulation.cc server.cc summary_json.cc)
target_include_directories(hbmpc_sim PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(hbmpc_sim PUBLIC hbmpc_model hbmpc_plan hbmpc_plant hbmpc_disturbances hbmpc_sensors hbmpc_bus hbmpc_msgs
                                       nlohmann_json::nlohmann_json spdlog::spdlog)
hbmpc_strict(hbmpc_sim)

add_executable(sim_server main.cc)
target_link_libraries(sim_server PRIVATE hbmpc_sim hbmpc_realtime_resources CLI11::CLI11)
hbmpc_strict(sim_server)
