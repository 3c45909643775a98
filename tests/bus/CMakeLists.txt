# Tests for bus/.
hbmpc_unit_test(receive_buffer_test SOURCES receive_buffer_test.cc LIBS hbmpc_bus)
hbmpc_unit_test(loss_counter_test SOURCES loss_counter_test.cc LIBS hbmpc_bus)
hbmpc_unit_test(name_value_flag_test SOURCES name_value_flag_test.cc LIBS hbmpc_bus)
hbmpc_unit_test(json_flag_test SOURCES json_flag_test.cc LIBS hbmpc_bus)
