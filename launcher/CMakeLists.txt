# hbmpc_launcher_core: child processes (also used by the logger's resim, scenario tests and
# benchmarks); hbmpc_launcher: running a scenario (the file format is scenario/); hbmpc: the
# command.
add_library(hbmpc_launcher_core child_process.cc)
target_include_directories(hbmpc_launcher_core PUBLIC ${PROJECT_SOURCE_DIR})
hbmpc_strict(hbmpc_launcher_core)

# It links no planner or cost: mpc_server checks a scenario's planner and cost settings itself
# (--check-config), and cmake/LinkGraph.cmake keeps it so.
add_library(hbmpc_launcher run_commands.cc progress_line.cc run.cc)
target_link_libraries(hbmpc_launcher PUBLIC hbmpc_scenario hbmpc_launcher_core hbmpc_bus hbmpc_model
                      hbmpc_task_manager_core hbmpc_logger yaml-cpp nlohmann_json::nlohmann_json
                      spdlog::spdlog)
hbmpc_strict(hbmpc_launcher)

add_executable(hbmpc main.cc)
target_link_libraries(hbmpc PRIVATE hbmpc_launcher CLI11::CLI11)
target_compile_definitions(hbmpc PRIVATE HBMPC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
hbmpc_strict(hbmpc)
add_dependencies(hbmpc sim_server mpc_server task_manager logger scripted_planner state_estimator)

# Evaluation campaigns: hbmpc_campaign is the library, hbmpc_eval the program that `hbmpc eval`
# hands its arguments to.
add_library(hbmpc_campaign campaign.cc eval.cc eval_report.cc eval_filmstrips.cc)
target_link_libraries(hbmpc_campaign PUBLIC hbmpc_launcher)
hbmpc_strict(hbmpc_campaign)

add_executable(hbmpc_eval eval_main.cc)
target_link_libraries(hbmpc_eval PRIVATE hbmpc_campaign CLI11::CLI11)
target_compile_definitions(hbmpc_eval PRIVATE HBMPC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
hbmpc_strict(hbmpc_eval)
add_dependencies(hbmpc_eval hbmpc viewer)
