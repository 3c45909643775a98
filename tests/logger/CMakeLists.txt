# Unit tests of the log reader, decoding, checks, export and report pieces; scenario tests of the
# logger process with the real stack.
set(dir ${CMAKE_CURRENT_LIST_DIR})
hbmpc_unit_test(log_file_test SOURCES ${dir}/log_file_test.cc LIBS hbmpc_logger)
hbmpc_unit_test(decoded_log_test SOURCES ${dir}/decoded_log_test.cc LIBS hbmpc_logger)
hbmpc_unit_test(concatenate_logs_test SOURCES ${dir}/concatenate_logs_test.cc LIBS hbmpc_logger)
hbmpc_unit_test(estimation_error_test SOURCES ${dir}/estimation_error_test.cc
                LIBS hbmpc_logger hbmpc_sim)
hbmpc_scenario_test(logger_scenario_test SOURCES ${dir}/logger_scenario_test.cc
                    LIBS hbmpc_logger hbmpc_scenario_support TIMEOUT 900)
target_compile_definitions(logger_scenario_test PRIVATE HBMPC_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                                        HBMPC_VERSION="${PROJECT_VERSION}")
add_dependencies(logger_scenario_test logger hbmpc sim_server task_manager scripted_planner
                 mpc_server)

hbmpc_scenario_test(logger_replay_scenario_test SOURCES ${dir}/replay_scenario_test.cc
                    LIBS hbmpc_logger hbmpc_scenario_support TIMEOUT 120)
add_dependencies(logger_replay_scenario_test logger sim_server scripted_planner)
hbmpc_scenario_test(logger_flush_scenario_test SOURCES ${dir}/flush_scenario_test.cc
                    LIBS hbmpc_logger hbmpc_scenario_support TIMEOUT 120)
add_dependencies(logger_flush_scenario_test logger)
hbmpc_scenario_test(logger_bad_input_test SOURCES ${dir}/bad_input_cli_test.cc
                    LIBS hbmpc_logger hbmpc_scenario_support TIMEOUT 300)
add_dependencies(logger_bad_input_test logger sim_server)
