# What tests share and test nothing themselves: allocation counting, messages of every type,
# child processes for scenario tests, and the processes scenario tests start beside the real ones.

# Counting allocations (replaces malloc: link only into test executables).
add_library(hbmpc_allocation_counter STATIC allocation_counter.cc)
target_include_directories(hbmpc_allocation_counter PUBLIC ${PROJECT_SOURCE_DIR})
hbmpc_strict(hbmpc_allocation_counter)

# One valid message of every type, and an address-space limit for the fuzz tests.
add_library(hbmpc_known_messages STATIC known_messages.cc memory_limit.cc)
target_include_directories(hbmpc_known_messages PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(hbmpc_known_messages PUBLIC hbmpc_msgs)
hbmpc_strict(hbmpc_known_messages)

# Scenario tests: the build's executables as child processes, waiting on a bus.
add_library(hbmpc_scenario_support INTERFACE)
target_include_directories(hbmpc_scenario_support INTERFACE ${PROJECT_SOURCE_DIR})
target_link_libraries(hbmpc_scenario_support INTERFACE hbmpc_launcher_core)
target_compile_definitions(hbmpc_scenario_support INTERFACE HBMPC_BIN_DIR="${PROJECT_BINARY_DIR}/bin")

# Processes that scenario tests and benchmarks start beside the real ones.
add_executable(scripted_planner scripted_planner.cc)
target_link_libraries(scripted_planner PRIVATE hbmpc_bus hbmpc_model hbmpc_plan CLI11::CLI11)
hbmpc_strict(scripted_planner)

add_executable(lossy_relay lossy_relay.cc)
target_link_libraries(lossy_relay PRIVATE hbmpc_msgs lcm_lib CLI11::CLI11)
hbmpc_strict(lossy_relay)
