# hbmpc_sensors: what the robot's sensors measure, read from the sim's mjData (sensors.h), and
# their seeded noise model (noise.h). No LCM: the message type is only a struct here.
add_library(hbmpc_sensors sensors.cc noise.cc)
target_include_directories(hbmpc_sensors PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(hbmpc_sensors PUBLIC mujoco_lib hbmpc_msgs hbmpc_model hbmpc_random
                                    nlohmann_json::nlohmann_json)
hbmpc_strict(hbmpc_sensors)
