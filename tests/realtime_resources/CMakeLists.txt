# Tests for realtime_resources/.
hbmpc_unit_test(realtime_resources_test SOURCES realtime_resources_test.cc
                LIBS hbmpc_realtime_resources)
