# hbmpc_model: loading scenes, interface fingerprints, seeded episode resets.
add_library(hbmpc_model model.cc fingerprint.cc reset.cc mujoco_log.cc)
target_include_directories(hbmpc_model PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(hbmpc_model PUBLIC mujoco_lib PRIVATE hbmpc_random spdlog::spdlog)
target_compile_definitions(hbmpc_model PRIVATE HBMPC_ASSETS_DIR="${HBMPC_ASSETS_DIR}")
hbmpc_strict(hbmpc_model)
