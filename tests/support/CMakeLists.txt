# Test-only support: counting allocations (replaces malloc: link only into test executables).
add_library(hbmpc_allocation_counter STATIC allocation_counter.cc)
target_include_directories(hbmpc_allocation_counter PUBLIC ${PROJECT_SOURCE_DIR})
hbmpc_strict(hbmpc_allocation_counter)
