# Tests for wire/: the .lcm schema parser, the layout-table emitter, the wire check and its fuzzing.
hbmpc_unit_test(lcm_schema_parser_test SOURCES lcm_schema_parser_test.cc LIBS hbmpc_lcm_schema)
hbmpc_unit_test(wire_schema_emitter_test SOURCES wire_schema_emitter_test.cc LIBS hbmpc_lcm_schema)
hbmpc_unit_test(wire_check_test SOURCES wire_check_test.cc
                LIBS hbmpc_wire hbmpc_known_messages)
hbmpc_unit_test(wire_fuzz_test SOURCES wire_fuzz_test.cc
                LIBS hbmpc_wire hbmpc_known_messages hbmpc_random)

# A struct with every construct the schema generator supports, through lcm-gen and the generator.
hbmpc_add_lcm_types(hbmpc_wire_sample PACKAGE hbmpc_wire_sample FILES every_construct_t.lcm CPP_ONLY)
hbmpc_add_lcm_wire_schemas(hbmpc_wire_sample_schemas
  GENERATOR lcm_schema_gen
  PACKAGE hbmpc_wire_sample
  FILES every_construct_t.lcm)
hbmpc_unit_test(wire_sample_test SOURCES wire_sample_test.cc
                LIBS hbmpc_wire hbmpc_wire_sample hbmpc_wire_sample_schemas hbmpc_lcm_schema
                     hbmpc_known_messages)
target_compile_definitions(wire_sample_test
  PRIVATE HBMPC_SAMPLE_LCM="${CMAKE_CURRENT_SOURCE_DIR}/every_construct_t.lcm")

