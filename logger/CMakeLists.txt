# hbmpc_logger: recording a bus into LCM logs and reading them back (report, export, replay,
# resim, check); logger: the process and its subcommands.
set(hbmpc_logger_sources
    log_file.cc message_types.cc sequence_tracker.cc decoded_log.cc run_metadata.cc
    event_queue.cc recorder.cc csv_table.cc export_csv.cc check.cc logged_scenario.cc report.cc
    replay.cc resim.cc estimation_error.cc)
list(TRANSFORM hbmpc_logger_sources PREPEND ${CMAKE_CURRENT_LIST_DIR}/)
add_library(hbmpc_logger ${hbmpc_logger_sources})
target_include_directories(hbmpc_logger PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(hbmpc_logger PUBLIC hbmpc_bus hbmpc_wire hbmpc_msgs hbmpc_task_manager_core
                      hbmpc_scenario hbmpc_launcher_core hbmpc_model hbmpc_state mujoco_lib
                      nlohmann_json::nlohmann_json spdlog::spdlog)
target_compile_definitions(hbmpc_logger PRIVATE HBMPC_VERSION="${PROJECT_VERSION}")
hbmpc_strict(hbmpc_logger)

add_executable(logger ${CMAKE_CURRENT_LIST_DIR}/main.cc)
target_link_libraries(logger PRIVATE hbmpc_logger CLI11::CLI11)
hbmpc_strict(logger)
