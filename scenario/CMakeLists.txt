# hbmpc_scenario: the scenario file format — parsing, --set overrides, the errors that name the file
# and key, and ToYaml — shared by `hbmpc run`, `hbmpc eval`, the logger (the scenario a log
# records) and the benchmarks. It knows the keys, not the planners or costs that read them.
add_library(hbmpc_scenario scenario.cc)
target_include_directories(hbmpc_scenario PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(hbmpc_scenario PUBLIC hbmpc_task_manager_core hbmpc_plant hbmpc_realtime_resources
                                     hbmpc_disturbances hbmpc_sensors
                                     PRIVATE yaml-cpp nlohmann_json::nlohmann_json)
hbmpc_strict(hbmpc_scenario)
