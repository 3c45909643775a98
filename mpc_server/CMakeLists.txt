# What every planner shares: the worker pool (planner.h is header-only).
add_library(hbmpc_planner_core thread_pool.cc degradation.cc)
target_include_directories(hbmpc_planner_core PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(hbmpc_planner_core PUBLIC Threads::Threads)
hbmpc_strict(hbmpc_planner_core)

add_subdirectory(ilqg)
add_subdirectory(rollout)
add_subdirectory(sampling)

# hbmpc_mpc_server: the loop on the bus and the planner factory; mpc_server: the process.
add_library(hbmpc_mpc_server server.cc plan_schedule.cc planner_factory.cc check_config.cc
                             state_message.cc latency_compensator.cc)
target_include_directories(hbmpc_mpc_server PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(hbmpc_mpc_server PUBLIC hbmpc_ilqg hbmpc_sampling hbmpc_rollout hbmpc_planner_core
                      hbmpc_costs hbmpc_bus hbmpc_state hbmpc_model hbmpc_plan spdlog::spdlog)
hbmpc_strict(hbmpc_mpc_server)

add_executable(mpc_server main.cc)
target_link_libraries(mpc_server PRIVATE hbmpc_mpc_server hbmpc_plant hbmpc_realtime_resources
                      CLI11::CLI11)
hbmpc_strict(mpc_server)
