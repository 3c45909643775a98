# The project's LCM message types. C++ headers (and a jar for lcm-spy) are generated at build time;
# wire/ generates its wire-check tables from the same list of files.
set(hbmpc_msgs_lcm_files
    robot_state_t.lcm
    plan_t.lcm
    episode_command_t.lcm
    episode_status_t.lcm
    planner_status_t.lcm
    heartbeat_t.lcm
    run_metadata_t.lcm
    disturbance_t.lcm
    robot_sensors_t.lcm)
hbmpc_add_lcm_types(hbmpc_msgs PACKAGE hbmpc_msgs FILES ${hbmpc_msgs_lcm_files})

list(TRANSFORM hbmpc_msgs_lcm_files PREPEND ${CMAKE_CURRENT_SOURCE_DIR}/)
set(HBMPC_MSGS_LCM_FILES ${hbmpc_msgs_lcm_files} CACHE INTERNAL "The hbmpc_msgs .lcm files")
