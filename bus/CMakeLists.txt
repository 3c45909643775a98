# hbmpc_bus: LCM plumbing shared by every process (wire-checked subscriptions, sequence numbers,
# counters, channel flags, the NAME=NUMBER and JSON flags, clocks).
add_library(hbmpc_bus bus.cc channels.cc counters.cc heartbeat.cc json_flag.cc loss_counter.cc
            name_value_flag.cc stop_signal.cc)
target_include_directories(hbmpc_bus PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(hbmpc_bus PUBLIC lcm_lib hbmpc_msgs hbmpc_wire spdlog::spdlog
                                nlohmann_json::nlohmann_json
                                PRIVATE CLI11::CLI11)
hbmpc_strict(hbmpc_bus)
