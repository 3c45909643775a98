# hbmpc_costs: the planner's costs: the residual cost base with its derivatives and norms, and the
# H1 task costs (Stand, Walk, Push; shaped and hb variants). The hb variant uses the rewards; the
# rewards never use the costs.
add_library(hbmpc_costs
  norms.cc cost.cc cost_derivatives.cc
  h1_sensors.cc shaping.cc h1_task_cost.cc stand_cost.cc walk_cost.cc push_cost.cc task_cost.cc)
target_include_directories(hbmpc_costs PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(hbmpc_costs PUBLIC hbmpc_rewards Eigen3::Eigen mujoco_lib)
hbmpc_strict(hbmpc_costs)
