# Finds the Debian 12 packages the project builds against. Each failure names the package to install
# (scripts/setup installs all of them).

function(hbmpc_require found package)
  if(NOT ${found})
    message(FATAL_ERROR "hbmpc: missing dependency; install the Debian package '${package}' "
                        "(or run ./scripts/setup)")
  endif()
endfunction()

# MuJoCo 2.2.2 (libmujoco-dev). Its exported CMake target needs libqhull-dev headers, so we locate
# the library directly and check the version from the header.
find_path(MUJOCO_INCLUDE_DIR mujoco/mujoco.h)
find_library(MUJOCO_LIBRARY mujoco)
hbmpc_require(MUJOCO_INCLUDE_DIR libmujoco-dev)
hbmpc_require(MUJOCO_LIBRARY libmujoco-dev)
file(STRINGS ${MUJOCO_INCLUDE_DIR}/mujoco/mujoco.h _mj_version REGEX "#define mjVERSION_HEADER")
string(REGEX MATCH "[0-9]+" _mj_version "${_mj_version}")
if(NOT _mj_version STREQUAL "222")
  message(FATAL_ERROR "hbmpc: needs MuJoCo 2.2.2 headers (mjVERSION_HEADER 222), found ${_mj_version}")
endif()
add_library(mujoco_lib INTERFACE)
target_include_directories(mujoco_lib SYSTEM INTERFACE ${MUJOCO_INCLUDE_DIR})
target_link_libraries(mujoco_lib INTERFACE ${MUJOCO_LIBRARY})

# LCM 1.3.1 (liblcm-dev, liblcm-bin): no CMake package; lcm-gen is driven by LcmTypes.cmake.
find_path(LCM_INCLUDE_DIR lcm/lcm-cpp.hpp)
find_library(LCM_LIBRARY lcm)
find_program(LCM_GEN lcm-gen)
hbmpc_require(LCM_INCLUDE_DIR liblcm-dev)
hbmpc_require(LCM_LIBRARY liblcm-dev)
hbmpc_require(LCM_GEN liblcm-bin)
add_library(lcm_lib INTERFACE)
target_include_directories(lcm_lib SYSTEM INTERFACE ${LCM_INCLUDE_DIR})
target_link_libraries(lcm_lib INTERFACE ${LCM_LIBRARY})

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(spdlog REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(GTest REQUIRED)
find_package(Threads REQUIRED)

# Optional: a JDK builds the types jar for lcm-spy.
find_package(Java COMPONENTS Development QUIET)
find_file(LCM_JAR lcm.jar PATHS /usr/share/java NO_DEFAULT_PATH)
