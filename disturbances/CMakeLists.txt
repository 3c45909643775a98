# hbmpc_disturbances: scheduled and random pushes and velocity kicks, resolved into whole physics
# steps for the sim, and the disturbance_t message that announces each one.
add_library(hbmpc_disturbances schedule.cc message.cc spec_json.cc)
target_include_directories(hbmpc_disturbances PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(hbmpc_disturbances PUBLIC mujoco_lib hbmpc_msgs nlohmann_json::nlohmann_json
                                         PRIVATE hbmpc_random)
hbmpc_strict(hbmpc_disturbances)
