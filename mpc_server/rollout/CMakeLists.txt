# Rolling plans out on the planning model (used by every planner).
add_library(hbmpc_rollout rollout.cc trajectory.cc)
target_include_directories(hbmpc_rollout PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(hbmpc_rollout PUBLIC hbmpc_plan hbmpc_costs mujoco_lib)
hbmpc_strict(hbmpc_rollout)
