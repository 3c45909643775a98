# Tests for model/.
hbmpc_unit_test(planning_contacts_test SOURCES planning_contacts_test.cc
                LIBS hbmpc_model hbmpc_plan_test_models)
hbmpc_unit_test(model_scenes_test SOURCES scenes_test.cc LIBS hbmpc_model)
