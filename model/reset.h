#pragma once
// Episode resets as HumanoidBench does them: keyframe, then U(-noise, noise) on every qpos entry
// (free joints included), zero velocity, then mj_forward. Seeded, hence reproducible.

#include <mujoco/mujoco.h>

#include <cstdint>
#include <string>

namespace hbmpc::model {

// Throws std::runtime_error if the keyframe does not exist.
void ResetToKeyframe(const mjModel* m, mjData* d, const std::string& keyframe, uint64_t seed,
                     double noise);

}  // namespace hbmpc::model
