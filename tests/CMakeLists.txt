# Unit tests (formulas, algorithms; no LCM bus) and scenario tests (real processes on a private bus).
include(GoogleTest)

# hbmpc_unit_test(<name> SOURCES ... LIBS ...): one gtest executable, each test registered with CTest.
function(hbmpc_unit_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/tests)
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gtest GTest::gtest_main)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR})
  hbmpc_strict(${name})
  gtest_discover_tests(${name} TEST_PREFIX "${name}." DISCOVERY_TIMEOUT 60 PROPERTIES LABELS unit)
endfunction()

# hbmpc_scenario_test(<name> SOURCES ... LIBS ... [TIMEOUT s]): a gtest executable that starts real
# processes; CTest runs it inside a private network namespace (scripts/private-bus) so that no LCM
# traffic leaves the machine. Scenario tests run one at a time (RESOURCE_LOCK) to keep timings honest.
function(hbmpc_scenario_test name)
  cmake_parse_arguments(ARG "" "TIMEOUT" "SOURCES;LIBS" ${ARGN})
  if(NOT ARG_TIMEOUT)
    set(ARG_TIMEOUT 300)
  endif()
  add_executable(${name} ${ARG_SOURCES})
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/tests)
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gtest GTest::gtest_main)
  hbmpc_strict(${name})
  add_test(NAME ${name} COMMAND ${PROJECT_SOURCE_DIR}/scripts/private-bus $<TARGET_FILE:${name}>)
  set_tests_properties(${name} PROPERTIES LABELS scenario TIMEOUT ${ARG_TIMEOUT}
                                          RESOURCE_LOCK private_bus_cpu)
endfunction()

add_subdirectory(support)
add_subdirectory(assets)
add_subdirectory(lcmtypes)
add_subdirectory(wire)
add_subdirectory(model)
add_subdirectory(plant)
add_subdirectory(realtime_resources)
add_subdirectory(disturbances)
add_subdirectory(sensors)
add_subdirectory(plan)
add_subdirectory(state)
add_subdirectory(state_estimator)
add_subdirectory(bus)
add_subdirectory(sim_server)
add_subdirectory(task_manager)
add_subdirectory(mpc_server)
add_subdirectory(scenario)
add_subdirectory(launcher)
add_subdirectory(logger)
add_subdirectory(viewer)
add_subdirectory(rewards)
add_subdirectory(costs)
add_subdirectory(reliability)

# Formatting: every tracked C++ file as .clang-format says (scripts/check-format; --fix mends).
add_test(NAME format_check COMMAND ${PROJECT_SOURCE_DIR}/scripts/check-format)
set_tests_properties(format_check PROPERTIES LABELS style TIMEOUT 300)
