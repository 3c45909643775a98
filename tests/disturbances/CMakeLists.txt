# Tests for disturbances/.
hbmpc_unit_test(disturbances_test SOURCES schedule_test.cc message_test.cc spec_json_test.cc
                LIBS hbmpc_disturbances hbmpc_model hbmpc_wire hbmpc_plan_test_models)
