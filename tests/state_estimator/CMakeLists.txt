# Tests for state_estimator/.
hbmpc_unit_test(imu_filter_test SOURCES imu_filter_test.cc LIBS hbmpc_state_estimator)
hbmpc_unit_test(estimator_mujoco_test SOURCES estimator_mujoco_test.cc
                LIBS hbmpc_state_estimator hbmpc_model)
hbmpc_unit_test(estimator_node_test SOURCES estimator_node_test.cc
                LIBS hbmpc_state_estimator_node hbmpc_model)
