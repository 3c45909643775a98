# hbmpc_state: checks every consumer of robot_state_t (state_check.h) and of robot_sensors_t
# (sensors_check.h) runs before trusting a message.
add_library(hbmpc_state state_check.cc sensors_check.cc)
target_include_directories(hbmpc_state PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(hbmpc_state PUBLIC mujoco_lib hbmpc_msgs hbmpc_bus hbmpc_sensors)
hbmpc_strict(hbmpc_state)
