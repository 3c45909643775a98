#include "viewer/mujoco_errors.h"

#include <mujoco/mujoco.h>
#include <spdlog/spdlog.h>

#include <cstdlib>

namespace hbmpc::viewer {
namespace {

void OnWarning(const char* message) { spdlog::warn("MuJoCo: {}", message); }

[[noreturn]] void OnError(const char* message) {
  spdlog::critical(
      "MuJoCo error: {} (if this is about OpenGL: check the driver with "
      "`eglinfo` or `glxinfo`, or run scripts/setup)",
      message);
  spdlog::shutdown();
  std::_Exit(3);
}

}  // namespace

void RouteMuJoCoErrors() {
  mju_user_warning = OnWarning;
  mju_user_error = OnError;
}

}  // namespace hbmpc::viewer
