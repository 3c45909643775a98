# tests for mpc_server/ilqg
hbmpc_unit_test(box_qp_test SOURCES box_qp_test.cc
                LIBS hbmpc_ilqg hbmpc_random hbmpc_allocation_counter)

# The sliding mass and its cost: the iLQG tests' own small system.
add_library(hbmpc_sliding_mass_fixture STATIC sliding_mass.cc)
target_include_directories(hbmpc_sliding_mass_fixture PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(hbmpc_sliding_mass_fixture PUBLIC hbmpc_costs hbmpc_plan_test_models
                                                        mujoco_lib)
hbmpc_strict(hbmpc_sliding_mass_fixture)

hbmpc_unit_test(ilqg_test SOURCES ilqg_test.cc
                LIBS hbmpc_ilqg hbmpc_sliding_mass_fixture hbmpc_allocation_counter)

# Diverging rollouts provoked and discarded (issue 8, scenario 9).
hbmpc_unit_test(ilqg_divergence_test SOURCES ilqg_divergence_test.cc
                LIBS hbmpc_ilqg hbmpc_sliding_mass_fixture)

# iLQG on the H1 Stand task (needs the task costs).
hbmpc_unit_test(ilqg_h1_stand_test SOURCES h1_stand_smoke_test.cc
                LIBS hbmpc_ilqg hbmpc_costs hbmpc_model)

# Not a test: per-phase timings on H1 Stand (run by hand; see the iLQG report).
add_executable(ilqg_stand_timing ilqg_stand_timing.cc)
set_target_properties(ilqg_stand_timing PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/tests)
target_link_libraries(ilqg_stand_timing PRIVATE hbmpc_ilqg hbmpc_costs hbmpc_model)
hbmpc_strict(ilqg_stand_timing)
