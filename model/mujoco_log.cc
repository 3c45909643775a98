#include "model/mujoco_log.h"

#include <mujoco/mujoco.h>
#include <spdlog/spdlog.h>

#include <cstdlib>

namespace hbmpc::model {
namespace {

void OnWarning(const char* message) { spdlog::warn("MuJoCo: {}", message); }

[[noreturn]] void OnError(const char* message) {
  spdlog::critical("MuJoCo error: {}", message);
  spdlog::shutdown();
  std::_Exit(3);
}

}  // namespace

void RouteMuJoCoMessagesToLog() {
  mju_user_warning = OnWarning;
  mju_user_error = OnError;
}

}  // namespace hbmpc::model
