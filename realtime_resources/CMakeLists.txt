# hbmpc_realtime_resources: parsing and applying what a realtime process asks of the OS —
# scheduling priority (SCHED_FIFO or nice), CPU affinity, memory locking — and the report of what
# it got. Linked by the realtime processes' mains and by scenario/ (which checks the values).
add_library(hbmpc_realtime_resources realtime_resources.cc flags.cc)
target_include_directories(hbmpc_realtime_resources PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(hbmpc_realtime_resources PUBLIC nlohmann_json::nlohmann_json CLI11::CLI11
                                                PRIVATE spdlog::spdlog)
hbmpc_strict(hbmpc_realtime_resources)
