# Operator tools: Java 17 launchers for lcm-spy and lcm-logplayer-gui. The copies in bin/ find the
# types jar at ../share/java/hbmpc_msgs.jar.
foreach(script lcm-spy lcm-logplayer-gui)
  configure_file(${script} ${PROJECT_BINARY_DIR}/bin/${script} COPYONLY)
  install(PROGRAMS ${script} DESTINATION bin)
endforeach()

# In-process lockstep episode printing the Walk reward's factors per window (docs/research/walk.md).
add_executable(walk_probe walk_probe.cc)
target_link_libraries(walk_probe PRIVATE hbmpc_sim hbmpc_mpc_server hbmpc_costs hbmpc_plant CLI11::CLI11)
hbmpc_strict(walk_probe)

add_subdirectory(push_trace)

# The state estimator on a recorded episode's true states (issue 20): errors and contact detection.
add_executable(estimator_probe estimator_probe.cc)
target_link_libraries(estimator_probe PRIVATE hbmpc_state_estimator hbmpc_model hbmpc_msgs lcm_lib
                                              nlohmann_json::nlohmann_json CLI11::CLI11)
target_include_directories(estimator_probe PRIVATE ${PROJECT_SOURCE_DIR})
hbmpc_strict(estimator_probe)
