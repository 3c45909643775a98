# tests for tasks/


hbmpc_unit_test(norms_test SOURCES norms_test.cc
                LIBS hbmpc_tasks hbmpc_random hbmpc_allocation_counter)
hbmpc_unit_test(tolerance_test SOURCES tolerance_test.cc LIBS hbmpc_tasks)
