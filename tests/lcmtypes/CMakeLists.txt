# Tests for lcmtypes/: encoded sizes, the types jar (C++-encoded messages decoded in Java) and
# tools/lcm-spy.

# The sizes lcmtypes/README.md states, against the shipped scenarios' real messages.
hbmpc_unit_test(encoded_size_test SOURCES encoded_size_test.cc
                LIBS hbmpc_msgs hbmpc_sim hbmpc_mpc_server hbmpc_costs hbmpc_scenario hbmpc_model
                     hbmpc_sensors)
target_compile_definitions(encoded_size_test PRIVATE HBMPC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# Java: C++-encoded messages decoded by the types jar, and tools/lcm-spy's classpath.
add_executable(lcmtypes_java_fixture java_fixture_writer.cc)
set_target_properties(lcmtypes_java_fixture PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/tests)
target_link_libraries(lcmtypes_java_fixture PRIVATE hbmpc_known_messages)
hbmpc_strict(lcmtypes_java_fixture)

set(java_tests lcmtypes_java_decode lcm_spy_types lcm_spy_headless lcm_spy_errors)
set(spy_test ${CMAKE_CURRENT_SOURCE_DIR}/lcm_spy_test.sh)
set(launcher ${PROJECT_BINARY_DIR}/bin/lcm-spy)
if(Java_JAVAC_EXECUTABLE AND Java_JAVA_EXECUTABLE AND hbmpc_msgs_JAR)
  set(classes ${CMAKE_CURRENT_BINARY_DIR}/java_test_classes)
  set(java_sources ${CMAKE_CURRENT_SOURCE_DIR}/JavaDecodeCheck.java
                   ${CMAKE_CURRENT_SOURCE_DIR}/SpyTypeCheck.java)
  add_custom_command(
    OUTPUT ${classes}/JavaDecodeCheck.class ${classes}/SpyTypeCheck.class
    COMMAND ${CMAKE_COMMAND} -E make_directory ${classes}
    COMMAND ${Java_JAVAC_EXECUTABLE} -Xlint:all -Werror -cp ${LCM_JAR}:${hbmpc_msgs_JAR}
            -d ${classes} ${java_sources}
    DEPENDS ${java_sources} ${hbmpc_msgs_JAR} hbmpc_msgs_jar
    COMMENT "javac: lcmtypes Java checks"
    VERBATIM)
  add_custom_target(lcmtypes_java_checks ALL
    DEPENDS ${classes}/JavaDecodeCheck.class ${classes}/SpyTypeCheck.class)
  add_dependencies(lcmtypes_java_fixture lcmtypes_java_checks)

  add_test(NAME lcmtypes_java_decode
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/java_decode_test.sh $<TARGET_FILE:lcmtypes_java_fixture>
            ${Java_JAVA_EXECUTABLE} ${LCM_JAR}:${hbmpc_msgs_JAR}:${classes}
            ${CMAKE_CURRENT_BINARY_DIR}/java_decode)
  add_test(NAME lcm_spy_types
    COMMAND ${spy_test} types ${launcher} $<TARGET_FILE:lcmtypes_java_fixture>
            ${Java_JAVA_EXECUTABLE} ${classes} ${CMAKE_CURRENT_BINARY_DIR}/spy_types)
  add_test(NAME lcm_spy_headless
    COMMAND ${PROJECT_SOURCE_DIR}/scripts/private-bus ${spy_test} headless ${launcher})
  add_test(NAME lcm_spy_errors
    COMMAND ${spy_test} errors ${launcher} ${CMAKE_CURRENT_BINARY_DIR}/spy_errors)
  set_tests_properties(${java_tests} PROPERTIES LABELS "unit;java" TIMEOUT 120)
else()
  foreach(test IN LISTS java_tests)
    add_test(NAME ${test} COMMAND sh -c "echo 'no JDK or liblcm-java: skipped'; exit 77")
  endforeach()
  set_tests_properties(${java_tests} PROPERTIES LABELS "unit;java" SKIP_RETURN_CODE 77)
endif()
