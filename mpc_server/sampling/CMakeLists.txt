# Predictive sampling planner.
add_library(hbmpc_sampling candidate_noise.cc sampling_planner.cc)
target_include_directories(hbmpc_sampling PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(hbmpc_sampling PUBLIC hbmpc_rollout hbmpc_planner_core hbmpc_random
                                            hbmpc_model mujoco_lib)
hbmpc_strict(hbmpc_sampling)
