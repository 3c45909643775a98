# Unit tests of the viewer's pieces that need no OpenGL; a scenario test that renders a real
# recorded run offscreen (EGL: no display needed), checks the clear errors without OpenGL, a
# display or ffmpeg, and, where xvfb-run is installed, snapshots the live viewer under Xvfb.
set(dir ${CMAKE_CURRENT_LIST_DIR})
hbmpc_unit_test(viewer_image_test SOURCES ${dir}/image_test.cc ${dir}/overlay_test.cc
                ${dir}/disturbance_arrows_test.cc
                LIBS hbmpc_viewer)
hbmpc_unit_test(viewer_log_timeline_test SOURCES ${dir}/log_timeline_test.cc LIBS hbmpc_viewer)
hbmpc_scenario_test(viewer_scenario_test SOURCES ${dir}/viewer_scenario_test.cc
                    LIBS hbmpc_viewer hbmpc_scenario_support TIMEOUT 600)
target_compile_definitions(viewer_scenario_test PRIVATE HBMPC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(viewer_scenario_test viewer hbmpc sim_server task_manager scripted_planner logger)
