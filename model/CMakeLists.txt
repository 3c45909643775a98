# hbmpc_model: loading scenes, looking up the shipped ones by name, interface fingerprints, seeded
# episode resets, planning-model contact filters.
add_library(hbmpc_model model.cc scenes.cc fingerprint.cc reset.cc mujoco_log.cc planning_contacts.cc)
target_include_directories(hbmpc_model PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(hbmpc_model PUBLIC mujoco_lib PRIVATE hbmpc_random spdlog::spdlog)
target_compile_definitions(hbmpc_model PRIVATE HBMPC_ASSETS_DIR="${HBMPC_ASSETS_DIR}")
hbmpc_strict(hbmpc_model)
