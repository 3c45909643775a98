# Tests for mpc_server/sampling (the point mass fixture lives in tests/mpc_server/rollout).
hbmpc_unit_test(sampling_planner_test SOURCES sampling_planner_test.cc
                LIBS hbmpc_sampling hbmpc_point_mass_fixture hbmpc_allocation_counter)
hbmpc_unit_test(candidate_noise_test SOURCES candidate_noise_test.cc
                LIBS hbmpc_mpc_server hbmpc_model hbmpc_plan_test_models)

# Timing for the report (not registered with CTest).
add_executable(sampling_timing sampling_timing.cc)
set_target_properties(sampling_timing PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/tests)
target_link_libraries(sampling_timing PRIVATE hbmpc_sampling hbmpc_point_mass_fixture hbmpc_model)
target_include_directories(sampling_timing PRIVATE ${PROJECT_SOURCE_DIR})
hbmpc_strict(sampling_timing)
