add_subdirectory(ilqg)
add_subdirectory(rollout)
add_subdirectory(sampling)
