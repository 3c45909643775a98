#include "task_manager/protocol.h"

#include <cmath>
#include <stdexcept>

namespace hbmpc::task_manager {

using rewards::TaskKind;

ProtocolKind ParseProtocol(const std::string& name) {
  if (name == "humanoidbench") return ProtocolKind::kHumanoidBench;
  if (name == "paper") return ProtocolKind::kPaper;
  if (name == "extended") return ProtocolKind::kExtended;
  throw std::invalid_argument("protocol '" + name +
                              "' is not one of humanoidbench, paper, extended");
}

const char* ProtocolName(ProtocolKind kind) {
  switch (kind) {
    case ProtocolKind::kHumanoidBench:
      return "humanoidbench";
    case ProtocolKind::kPaper:
      return "paper";
    case ProtocolKind::kExtended:
      return "extended";
  }
  return "?";
}

Protocol MakeProtocol(ProtocolKind kind, TaskKind task, double physics_timestep,
                      double episode_seconds, int physics_steps_per_reward) {
  Protocol p;
  p.kind = kind;
  switch (kind) {
    case ProtocolKind::kHumanoidBench:
      p.physics_steps_per_reward = 10;
      p.num_rewards = task == TaskKind::kPush ? 500 : 1000;
      break;
    case ProtocolKind::kPaper:
      p.physics_steps_per_reward = 1;
      p.num_rewards = 1000;
      break;
    case ProtocolKind::kExtended:
      p.physics_steps_per_reward = 10;
      p.end_on_success = false;
      p.respawn_targets = true;
      if (episode_seconds <= 0) {
        throw std::invalid_argument(
            "the extended protocol needs episode_seconds > 0 (it has no default length)");
      }
      break;
  }
  if (physics_steps_per_reward < 0) {
    throw std::invalid_argument("physics_steps_per_reward must be >= 1 (0: the protocol's)");
  }
  if (physics_steps_per_reward > 0) p.physics_steps_per_reward = physics_steps_per_reward;
  if (episode_seconds < 0 || !std::isfinite(episode_seconds)) {
    throw std::invalid_argument("episode_seconds must be finite and > 0 (0: the protocol's)");
  }
  if (episode_seconds > 0) {
    const double step = physics_timestep * p.physics_steps_per_reward;
    const double rewards = episode_seconds / step;
    if (std::abs(rewards - std::round(rewards)) > 1e-6 || std::round(rewards) < 1) {
      throw std::invalid_argument("episode_seconds " + std::to_string(episode_seconds) +
                                  " is not a whole number of " + std::to_string(step) +
                                  " s protocol steps");
    }
    p.num_rewards = static_cast<int64_t>(std::llround(rewards));
  }
  return p;
}

}  // namespace hbmpc::task_manager
