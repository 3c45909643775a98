# hbmpc_task_manager: the episode protocol (scoring core without transport, and its LCM loop);
# task_manager: the process.
add_library(hbmpc_task_manager protocol.cc walk_schedule.cc episode.cc checkpoint.cc server.cc
                              summary_json.cc)
target_include_directories(hbmpc_task_manager PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(hbmpc_task_manager PUBLIC hbmpc_rewards hbmpc_bus hbmpc_model
                      hbmpc_state hbmpc_random nlohmann_json::nlohmann_json spdlog::spdlog)
hbmpc_strict(hbmpc_task_manager)

add_executable(task_manager main.cc)
target_link_libraries(task_manager PRIVATE hbmpc_task_manager CLI11::CLI11)
hbmpc_strict(task_manager)
