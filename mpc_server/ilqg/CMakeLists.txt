# iLQG: box QP, backward pass, warm start and the planner.
add_library(hbmpc_ilqg
  backward_pass.cc
  box_qp.cc
  ilqg.cc
  ilqg_settings.cc
  retime.cc)
target_include_directories(hbmpc_ilqg PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(hbmpc_ilqg PUBLIC Eigen3::Eigen mujoco_lib hbmpc_plan hbmpc_costs
                                        hbmpc_rollout hbmpc_planner_core hbmpc_model)
hbmpc_strict(hbmpc_ilqg)
