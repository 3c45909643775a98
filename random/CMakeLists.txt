add_library(hbmpc_random INTERFACE)
target_include_directories(hbmpc_random INTERFACE ${PROJECT_SOURCE_DIR})
