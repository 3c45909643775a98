# push_trace: an in-process Push episode with a per-step trace of hands, box and target.
add_executable(push_trace push_trace.cc)
target_link_libraries(push_trace PRIVATE hbmpc_sim hbmpc_task_manager hbmpc_mpc_server
                                         hbmpc_costs hbmpc_model CLI11::CLI11)
hbmpc_strict(push_trace)
