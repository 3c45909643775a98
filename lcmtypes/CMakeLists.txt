# The project's LCM message types. C++ headers (and a jar for lcm-spy) are generated at build time,
# and so are the wire-check tables, from the same list of files.
set(hbmpc_msgs_lcm_files
    robot_state_t.lcm
    plan_t.lcm
    episode_command_t.lcm
    episode_status_t.lcm
    planner_status_t.lcm
    heartbeat_t.lcm
    run_metadata_t.lcm)
hbmpc_add_lcm_types(hbmpc_msgs PACKAGE hbmpc_msgs FILES ${hbmpc_msgs_lcm_files})

# Parser of the .lcm subset the project uses, and the host tool that emits the wire schemas.
add_library(hbmpc_lcm_schema STATIC lcm_schema_parser.cc lcm_fingerprint.cc wire_schema_emitter.cc)
target_include_directories(hbmpc_lcm_schema PUBLIC ${PROJECT_SOURCE_DIR})
hbmpc_strict(hbmpc_lcm_schema)

add_executable(lcm_schema_gen lcm_schema_gen.cc)
set_target_properties(lcm_schema_gen PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
target_link_libraries(lcm_schema_gen PRIVATE hbmpc_lcm_schema)
hbmpc_strict(lcm_schema_gen)

hbmpc_add_lcm_wire_schemas(hbmpc_msgs_wire_schemas
  GENERATOR lcm_schema_gen
  PACKAGE hbmpc_msgs
  FILES ${hbmpc_msgs_lcm_files})

# Wire validation before decode (lcmtypes/wire_check.h).
add_library(hbmpc_wire STATIC wire_check.cc)
target_include_directories(hbmpc_wire PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(hbmpc_wire PUBLIC hbmpc_msgs hbmpc_msgs_wire_schemas)
hbmpc_strict(hbmpc_wire)
