# hbmpc_state: checks every consumer of robot_state_t runs before trusting a state.
add_library(hbmpc_state state_check.cc)
target_include_directories(hbmpc_state PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(hbmpc_state PUBLIC mujoco_lib hbmpc_msgs hbmpc_bus)
hbmpc_strict(hbmpc_state)
