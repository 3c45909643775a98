# hbmpc_task_costs: the H1 task costs (Stand, Walk, Push; shaped and hb variants).
add_library(hbmpc_task_costs
  h1_sensors.cc shaping.cc h1_task_cost.cc stand_cost.cc walk_cost.cc push_cost.cc task_cost.cc)
target_include_directories(hbmpc_task_costs PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(hbmpc_task_costs PUBLIC hbmpc_tasks hbmpc_humanoidbench mujoco_lib)
hbmpc_strict(hbmpc_task_costs)
