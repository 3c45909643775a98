#pragma once
// The episode protocols: how often a reward is read, how long an episode is, when it ends.
//   humanoidbench — HumanoidBench's own: a reward every 10 physics steps (50 Hz), 1000 of them
//                   (20 s) for Stand and Walk, 500 (10 s) for Push; Stand/Walk end when the pelvis
//                   falls below 0.2 m, Push on success.
//   paper         — the paper's evaluation: a reward at every physics step, 1000 of them (2 s);
//                   the same terminations.
//   extended      — any length; a reward every 10 physics steps unless set otherwise; Push targets
//                   re-spawn whenever the box is within 0.05 m of the target instead of ending.
// Scores are reported as the sum and per 1000 protocol steps, so different lengths compare.

#include <cstdint>
#include <string>

#include "rewards/task_kind.h"

namespace hbmpc::task_manager {

enum class ProtocolKind { kHumanoidBench, kPaper, kExtended };
// "humanoidbench" | "paper" | "extended"; throws std::invalid_argument naming the allowed values.
ProtocolKind ParseProtocol(const std::string& name);
const char* ProtocolName(ProtocolKind kind);

struct Protocol {
  ProtocolKind kind = ProtocolKind::kHumanoidBench;
  int physics_steps_per_reward = 10;
  int64_t num_rewards = 1000;    // episode length in protocol steps
  bool end_on_fall = true;       // Stand/Walk: end when the pelvis falls below 0.2 m
  bool end_on_success = true;    // Push: end at the first success
  bool respawn_targets = false;  // Push: draw a new target at each success instead
};

// The protocol's defaults for a task. episode_seconds > 0 overrides the length (it must be a whole
// number of protocol steps); physics_steps_per_reward > 0 overrides the reward cadence. Throws
// std::invalid_argument with what is allowed.
Protocol MakeProtocol(ProtocolKind kind, rewards::TaskKind task, double physics_timestep,
                      double episode_seconds = 0, int physics_steps_per_reward = 0);

}  // namespace hbmpc::task_manager
