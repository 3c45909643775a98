# Tests for plant/.
hbmpc_unit_test(plant_test SOURCES plant_test.cc
                LIBS hbmpc_plant hbmpc_model hbmpc_plan_test_models)
