# hbmpc_state_estimator: the floating-base filter, leg kinematics, contact detection and the
# estimate as a MuJoCo state; no LCM (state_estimator/README.md).
add_library(hbmpc_state_estimator imu_filter.cc robot_layout.cc leg_kinematics.cc
                                  contact_detector.cc estimator.cc)
target_include_directories(hbmpc_state_estimator PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(hbmpc_state_estimator PUBLIC mujoco_lib hbmpc_model Eigen3::Eigen)
hbmpc_strict(hbmpc_state_estimator)
