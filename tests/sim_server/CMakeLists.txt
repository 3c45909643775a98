# Unit tests of the physics core, and scenario tests of the sim_server process.
hbmpc_unit_test(simulation_test SOURCES simulation_test.cc LIBS hbmpc_sim)
hbmpc_unit_test(latency_histogram_test SOURCES latency_histogram_test.cc LIBS hbmpc_sim)

hbmpc_scenario_test(sim_scenario_test SOURCES sim_scenario_test.cc
                    LIBS hbmpc_bus hbmpc_scenario_support TIMEOUT 300)
add_dependencies(sim_scenario_test sim_server scripted_planner)
