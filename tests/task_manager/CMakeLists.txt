hbmpc_unit_test(episode_test SOURCES episode_test.cc LIBS hbmpc_task_manager)
