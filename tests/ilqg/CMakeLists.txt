# tests for mpc_server/ilqg
hbmpc_unit_test(box_qp_test SOURCES box_qp_test.cc
                LIBS hbmpc_ilqg hbmpc_random hbmpc_allocation_counter)
