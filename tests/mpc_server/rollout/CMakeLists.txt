# Tests for mpc_server/rollout/.

# The point mass and its cost, shared with tests/mpc_server/sampling.
add_library(hbmpc_point_mass_fixture STATIC point_mass.cc)
target_include_directories(hbmpc_point_mass_fixture PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(hbmpc_point_mass_fixture PUBLIC hbmpc_costs hbmpc_plan_test_models mujoco_lib)
hbmpc_strict(hbmpc_point_mass_fixture)

hbmpc_unit_test(rollout_test SOURCES rollout_test.cc
                LIBS hbmpc_rollout hbmpc_point_mass_fixture hbmpc_allocation_counter)
