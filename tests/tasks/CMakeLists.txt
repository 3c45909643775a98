# tests for tasks/

# Replaces malloc to count allocations; shared with tests/ilqg.
add_library(hbmpc_allocation_counter STATIC allocation_counter.cc)
target_include_directories(hbmpc_allocation_counter PUBLIC ${PROJECT_SOURCE_DIR})
hbmpc_strict(hbmpc_allocation_counter)

hbmpc_unit_test(norms_test SOURCES norms_test.cc
                LIBS hbmpc_tasks hbmpc_random hbmpc_allocation_counter)
hbmpc_unit_test(tolerance_test SOURCES tolerance_test.cc LIBS hbmpc_tasks)
