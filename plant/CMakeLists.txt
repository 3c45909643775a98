# hbmpc_plant: changes to the simulator's compiled model only (friction, payload, masses, servo
# gains, joint damping and armature, the Push box), drawn per episode from ranges and a seed.
add_library(hbmpc_plant plant.cc)
target_include_directories(hbmpc_plant PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(hbmpc_plant PUBLIC mujoco_lib nlohmann_json::nlohmann_json
                                  PRIVATE hbmpc_model hbmpc_random)
hbmpc_strict(hbmpc_plant)
