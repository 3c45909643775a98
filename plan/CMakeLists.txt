# Plans: evaluation into controls (sim_server and planner rollouts), validation, and the wire type.
add_library(hbmpc_plan
  evaluator.cc
  plan_validation.cc
  plan_message.cc)
target_include_directories(hbmpc_plan PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(hbmpc_plan PUBLIC mujoco_lib hbmpc_msgs)
hbmpc_strict(hbmpc_plan)
