# tests/cost_base: the Cost base class (parameters, stage cost) and its derivatives.
hbmpc_unit_test(cost_test SOURCES cost_test.cc LIBS hbmpc_tasks)
hbmpc_unit_test(cost_derivatives_test SOURCES cost_derivatives_test.cc
                LIBS hbmpc_tasks hbmpc_plan_test_models hbmpc_allocation_counter)
