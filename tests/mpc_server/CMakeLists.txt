hbmpc_scenario_test(mpc_scenario_test SOURCES mpc_scenario_test.cc
                    LIBS hbmpc_bus hbmpc_sim hbmpc_scenario_support TIMEOUT 300)
add_dependencies(mpc_scenario_test mpc_server)

hbmpc_unit_test(latency_compensator_test SOURCES latency_compensator_test.cc
                LIBS hbmpc_mpc_server hbmpc_sim)

hbmpc_unit_test(hot_path_allocation_test SOURCES hot_path_allocation_test.cc
                LIBS hbmpc_mpc_server hbmpc_sim hbmpc_allocation_counter)

hbmpc_unit_test(end_link_contacts_setting_test SOURCES end_link_contacts_setting_test.cc
                LIBS hbmpc_mpc_server hbmpc_model)

hbmpc_unit_test(thread_pool_test SOURCES thread_pool_test.cc
                LIBS hbmpc_planner_core hbmpc_allocation_counter)

add_subdirectory(rollout)
add_subdirectory(ilqg)
add_subdirectory(sampling)

hbmpc_unit_test(plan_schedule_test SOURCES plan_schedule_test.cc LIBS hbmpc_mpc_server)
hbmpc_unit_test(check_config_test SOURCES check_config_test.cc LIBS hbmpc_mpc_server hbmpc_model)

hbmpc_unit_test(degradation_test SOURCES degradation_test.cc LIBS hbmpc_planner_core)
