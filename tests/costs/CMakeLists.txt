# Tests for costs/: the H1 task costs on the real scenes, the cost base and the norms.
add_library(hbmpc_costs_test_scene STATIC h1_scene.cc)
target_include_directories(hbmpc_costs_test_scene PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(hbmpc_costs_test_scene PUBLIC hbmpc_model hbmpc_costs mujoco_lib)
hbmpc_strict(hbmpc_costs_test_scene)

hbmpc_unit_test(costs_layout_test SOURCES layout_test.cc
                LIBS hbmpc_costs hbmpc_costs_test_scene)
hbmpc_unit_test(costs_residual_values_test SOURCES residual_values_test.cc
                LIBS hbmpc_costs hbmpc_costs_test_scene)
hbmpc_unit_test(costs_parameters_test SOURCES parameters_test.cc
                LIBS hbmpc_costs hbmpc_costs_test_scene hbmpc_plan_test_models)
hbmpc_unit_test(costs_jacobian_test SOURCES jacobian_test.cc
                LIBS hbmpc_costs hbmpc_costs_test_scene hbmpc_model hbmpc_random)
hbmpc_unit_test(costs_thread_safety_test SOURCES thread_safety_test.cc
                LIBS hbmpc_costs hbmpc_costs_test_scene hbmpc_allocation_counter)
find_package(Threads REQUIRED)
target_link_libraries(costs_thread_safety_test PRIVATE Threads::Threads)

# The residual cost base (parameters, stage cost), its derivatives, and the norms.
hbmpc_unit_test(cost_test SOURCES cost_test.cc LIBS hbmpc_costs)
hbmpc_unit_test(cost_derivatives_test SOURCES cost_derivatives_test.cc
                LIBS hbmpc_costs hbmpc_plan_test_models hbmpc_allocation_counter)
hbmpc_unit_test(norms_test SOURCES norms_test.cc
                LIBS hbmpc_costs hbmpc_random hbmpc_allocation_counter)
hbmpc_unit_test(costs_goals_test SOURCES goals_test.cc LIBS hbmpc_costs hbmpc_costs_test_scene)
