# Tests for state_estimator/.
hbmpc_unit_test(imu_filter_test SOURCES imu_filter_test.cc LIBS hbmpc_state_estimator)
hbmpc_unit_test(estimator_mujoco_test SOURCES estimator_mujoco_test.cc
                LIBS hbmpc_state_estimator hbmpc_model)
