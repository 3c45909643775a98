# Operator tools: Java 17 launchers for lcm-spy and lcm-logplayer-gui. The copies in bin/ find the
# types jar at ../share/java/hbmpc_msgs.jar.
foreach(script lcm-spy lcm-logplayer-gui)
  configure_file(${script} ${PROJECT_BINARY_DIR}/bin/${script} COPYONLY)
  install(PROGRAMS ${script} DESTINATION bin)
endforeach()
