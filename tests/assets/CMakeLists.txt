# Tests for assets/: the compiled H1 model and task scenes against the facts in
# shared/reference/h1.md (copied into h1_facts_table.h so the tests stand alone).
hbmpc_unit_test(assets_test
  SOURCES h1_model_test.cc h1_home_test.cc push_scene_test.cc
  LIBS mujoco_lib)
target_compile_definitions(assets_test PRIVATE HBMPC_ASSETS_DIR="${HBMPC_ASSETS_DIR}")
# Links no project library, so it needs the repo-rooted include path itself.
target_include_directories(assets_test PRIVATE ${PROJECT_SOURCE_DIR})

# mujoco-compile exits 0 even when it rejects the XML, and asks before overwriting its output, so
# each test removes the old .mjb, then requires a new one and no error in the output.
find_program(MUJOCO_COMPILE mujoco-compile)
if(MUJOCO_COMPILE)
  foreach(scene stand walk push)
    set(mjb ${CMAKE_CURRENT_BINARY_DIR}/${scene}.mjb)
    add_test(NAME assets_mujoco_compile_${scene}
             COMMAND sh -c "rm -f '${mjb}' && '${MUJOCO_COMPILE}' \
                            '${HBMPC_ASSETS_DIR}/scenes/${scene}.xml' '${mjb}' && test -s '${mjb}'"
             WORKING_DIRECTORY /)
    set_tests_properties(assets_mujoco_compile_${scene} PROPERTIES
                         FAIL_REGULAR_EXPRESSION "[Ee]rror" LABELS unit)
  endforeach()
else()
  message(WARNING "hbmpc: mujoco-compile not found (Debian package libmujoco-samples); "
                  "the assets_mujoco_compile_* tests are skipped")
endif()
