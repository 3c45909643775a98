# Tests for bus/.
hbmpc_unit_test(receive_buffer_test SOURCES receive_buffer_test.cc LIBS hbmpc_bus)
hbmpc_unit_test(sequence_tracker_test SOURCES sequence_tracker_test.cc LIBS hbmpc_bus)
