cmake_minimum_required(VERSION 3.25)
project(hbmpc VERSION 0.1.0 LANGUAGES C CXX)

# Model-predictive control for the Unitree H1 on the HumanoidBench tasks, as LCM services.
# Everything is built from Debian 12 packages; see scripts/setup for the list.

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/lib)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/lib)

include(cmake/Dependencies.cmake)
include(cmake/ProjectTarget.cmake)
include(cmake/LcmTypes.cmake)
include(cmake/LinkGraph.cmake)

enable_testing()

# Where the project's MJCF scenes live; compiled into the binaries as the default search path.
set(HBMPC_ASSETS_DIR ${PROJECT_SOURCE_DIR}/assets)

add_subdirectory(lcmtypes)
add_subdirectory(wire)
add_subdirectory(random)
add_subdirectory(model)
add_subdirectory(plant)
add_subdirectory(realtime_resources)
add_subdirectory(disturbances)
add_subdirectory(sensors)
add_subdirectory(plan)
add_subdirectory(state)
add_subdirectory(state_estimator)
add_subdirectory(bus)
add_subdirectory(rewards)
add_subdirectory(costs)
add_subdirectory(sim_server)
add_subdirectory(task_manager)
add_subdirectory(scenario)
add_subdirectory(mpc_server)
add_subdirectory(launcher)
add_subdirectory(logger)
add_subdirectory(viewer)
add_subdirectory(tools)
add_subdirectory(bench)
add_subdirectory(tests)

# The tools that read logs and show runs stay free of the planners and costs (issue 18): they need
# the scenario format, the bus, the model and the rewards, and a change that pulls a planner in
# fails here, at configure time.
set(hbmpc_planning_libraries hbmpc_mpc_server hbmpc_ilqg hbmpc_sampling hbmpc_rollout
    hbmpc_planner_core hbmpc_costs)
foreach(tool hbmpc_launcher hbmpc_logger hbmpc_viewer logger viewer hbmpc)
  hbmpc_forbid_links(${tool} FORBIDDEN ${hbmpc_planning_libraries})
endforeach()
