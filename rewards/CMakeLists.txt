# hbmpc_rewards: HumanoidBench's rewards (Stand, Walk, Push) and the tolerance they are built from.
# One implementation for the task manager's score, the logger's report and the planner's hb cost
# term; it links no planner or cost code.
add_library(hbmpc_rewards tolerance.cc task_kind.cc sensor_map.cc reward.cc factor_list.cc)
target_include_directories(hbmpc_rewards PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(hbmpc_rewards PUBLIC mujoco_lib)
hbmpc_strict(hbmpc_rewards)
