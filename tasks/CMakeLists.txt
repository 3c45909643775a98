# hbmpc_tasks: shared domain code (rewards, norms, costs).
add_library(hbmpc_tasks norms.cc tolerance.cc cost.cc cost_derivatives.cc)
target_include_directories(hbmpc_tasks PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(hbmpc_tasks PUBLIC Eigen3::Eigen mujoco_lib)
hbmpc_strict(hbmpc_tasks)

add_subdirectory(humanoidbench)
add_subdirectory(costs)
