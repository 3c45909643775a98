# tests for rewards/
add_library(hbmpc_rewards_scene_fixture STATIC scene_fixture.cc)
target_include_directories(hbmpc_rewards_scene_fixture PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(hbmpc_rewards_scene_fixture PUBLIC hbmpc_model mujoco_lib)
hbmpc_strict(hbmpc_rewards_scene_fixture)

hbmpc_unit_test(humanoidbench_task_kind_test SOURCES task_kind_test.cc LIBS hbmpc_rewards)
hbmpc_unit_test(humanoidbench_sensor_map_test SOURCES sensor_map_test.cc
                LIBS hbmpc_rewards hbmpc_model hbmpc_plan_test_models)
hbmpc_unit_test(humanoidbench_stand_walk_reward_test SOURCES stand_walk_reward_test.cc
                LIBS hbmpc_rewards hbmpc_rewards_scene_fixture hbmpc_allocation_counter)
hbmpc_unit_test(humanoidbench_push_reward_test SOURCES push_reward_test.cc
                LIBS hbmpc_rewards hbmpc_rewards_scene_fixture hbmpc_allocation_counter)
hbmpc_unit_test(humanoidbench_factor_list_test SOURCES factor_list_test.cc LIBS hbmpc_rewards)
hbmpc_unit_test(tolerance_test SOURCES tolerance_test.cc LIBS hbmpc_rewards)
