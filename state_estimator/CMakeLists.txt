# hbmpc_state_estimator: the floating-base filter, leg kinematics, contact detection and the
# estimate as a MuJoCo state; no LCM (state_estimator/README.md).
add_library(hbmpc_state_estimator imu_filter.cc robot_layout.cc leg_kinematics.cc leg_load.cc
                                  contact_detector.cc estimator.cc)
target_include_directories(hbmpc_state_estimator PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(hbmpc_state_estimator PUBLIC mujoco_lib hbmpc_model Eigen3::Eigen)
hbmpc_strict(hbmpc_state_estimator)

# The process's per-message work without the bus (checks, re-initialisation, the state message).
add_library(hbmpc_state_estimator_node sensors_message.cc estimator_node.cc)
target_include_directories(hbmpc_state_estimator_node PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(hbmpc_state_estimator_node PUBLIC hbmpc_state_estimator hbmpc_msgs hbmpc_bus
                                                        hbmpc_model hbmpc_state hbmpc_sensors)
hbmpc_strict(hbmpc_state_estimator_node)

add_executable(state_estimator main.cc)
target_link_libraries(state_estimator PRIVATE hbmpc_state_estimator_node hbmpc_bus hbmpc_model
                                              CLI11::CLI11 spdlog::spdlog)
hbmpc_strict(state_estimator)
