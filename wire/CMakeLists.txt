# Wire validation before decode: a parser of the .lcm subset the project uses, the host tool that
# emits a layout table per type from lcmtypes/*.lcm at build time, and the check that walks an
# encoded message with its table (wire/wire_check.h).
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
  FILES ${HBMPC_MSGS_LCM_FILES})

add_library(hbmpc_wire STATIC wire_check.cc)
target_include_directories(hbmpc_wire PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(hbmpc_wire PUBLIC hbmpc_msgs hbmpc_msgs_wire_schemas)
hbmpc_strict(hbmpc_wire)
