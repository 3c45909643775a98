#Tests for plan /.
add_library(hbmpc_plan_test_models STATIC test_models.cc)
    target_include_directories(hbmpc_plan_test_models PUBLIC ${PROJECT_SOURCE_DIR})
        target_link_libraries(hbmpc_plan_test_models PUBLIC mujoco_lib)
            hbmpc_strict(hbmpc_plan_test_models)

                hbmpc_unit_test(plan_interpolation_test SOURCES interpolation_test.cc LIBS
                                    hbmpc_plan hbmpc_plan_test_models)
                    hbmpc_unit_test(plan_feedback_test SOURCES feedback_test.cc LIBS hbmpc_plan
                                        hbmpc_plan_test_models)
                        hbmpc_unit_test(plan_message_test SOURCES plan_message_test.cc LIBS
                                            hbmpc_plan hbmpc_plan_test_models)
