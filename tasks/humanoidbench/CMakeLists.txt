# hbmpc_humanoidbench: HumanoidBench's rewards (Stand, Walk, Push), shared by the planner's hb cost
# term and the task manager's score.
add_library(hbmpc_humanoidbench task_kind.cc sensor_map.cc reward.cc factor_list.cc)
target_include_directories(hbmpc_humanoidbench PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(hbmpc_humanoidbench PUBLIC hbmpc_tasks mujoco_lib)
hbmpc_strict(hbmpc_humanoidbench)
