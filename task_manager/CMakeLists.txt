# hbmpc_task_manager_core: scoring an episode without transport (protocols, walk goals, the
# Episode, the config and report types, summary.json) — what the logger's report from a log needs;
# hbmpc_task_manager: its LCM loop and checkpoint; task_manager: the process.
add_library(hbmpc_task_manager_core protocol.cc walk_schedule.cc episode.cc report.cc
                                    summary_json.cc disturbance_tally.cc)
target_include_directories(hbmpc_task_manager_core PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(hbmpc_task_manager_core PUBLIC hbmpc_rewards hbmpc_msgs hbmpc_random
                      mujoco_lib nlohmann_json::nlohmann_json)
hbmpc_strict(hbmpc_task_manager_core)

add_library(hbmpc_task_manager checkpoint.cc server.cc)
target_link_libraries(hbmpc_task_manager PUBLIC hbmpc_task_manager_core hbmpc_bus hbmpc_model
                      hbmpc_state hbmpc_disturbances nlohmann_json::nlohmann_json spdlog::spdlog)
hbmpc_strict(hbmpc_task_manager)

add_executable(task_manager main.cc)
target_link_libraries(task_manager PRIVATE hbmpc_task_manager hbmpc_realtime_resources CLI11::CLI11)
hbmpc_strict(task_manager)
