# hbmpc_viewer: drawing scenes, traces and overlays with MuJoCo's renderer, offscreen frames of logs
# (EGL), PNG and MP4 output, and the live window (GLFW); viewer: the executable.
find_library(EGL_LIBRARY EGL)
hbmpc_require(EGL_LIBRARY libegl-dev)
find_path(EGL_INCLUDE_DIR EGL/egl.h)
hbmpc_require(EGL_INCLUDE_DIR libegl-dev)
find_package(PNG QUIET)
hbmpc_require(PNG_FOUND libpng-dev)
find_package(glfw3 QUIET)
hbmpc_require(glfw3_FOUND libglfw3-dev)

set(hbmpc_viewer_sources
    image.cc offscreen_gl.cc camera.cc scene_renderer.cc planned_trace.cc overlay.cc
    log_timeline.cc log_renderer.cc video.cc live_viewer.cc mujoco_errors.cc
    disturbance_arrows.cc)
list(TRANSFORM hbmpc_viewer_sources PREPEND ${CMAKE_CURRENT_LIST_DIR}/)
add_library(hbmpc_viewer ${hbmpc_viewer_sources})
target_include_directories(hbmpc_viewer PUBLIC ${PROJECT_SOURCE_DIR})
target_include_directories(hbmpc_viewer SYSTEM PRIVATE ${EGL_INCLUDE_DIR})
target_link_libraries(hbmpc_viewer PUBLIC hbmpc_logger hbmpc_plan hbmpc_model hbmpc_bus hbmpc_disturbances mujoco_lib
                      spdlog::spdlog PRIVATE ${EGL_LIBRARY} PNG::PNG glfw)
hbmpc_strict(hbmpc_viewer)

add_executable(viewer ${CMAKE_CURRENT_LIST_DIR}/main.cc)
target_link_libraries(viewer PRIVATE hbmpc_viewer CLI11::CLI11)
hbmpc_strict(viewer)
