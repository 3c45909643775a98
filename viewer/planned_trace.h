#pragma once
// What a plan predicts, as paths to draw: the plan is rolled out from the state it answers with the
// same evaluator the sim uses (plan/evaluator.h), and the torso and hands are sampled along the
// way. The rollout runs in the viewer's own process on its own data, so drawing a plan costs the
// planner and the sim nothing.

#include <mujoco/mujoco.h>

#include <string>
#include <vector>

#include "hbmpc_msgs/robot_state_t.hpp"
#include "plan/evaluator.h"
#include "plan/plan.h"
#include "viewer/scene_renderer.h"

namespace hbmpc::viewer {

// Resets d and sets its state (qpos, qvel, act, mocap, ctrl, time) from a state message, then
// runs mj_forward. Throws
// std::runtime_error when the message's sizes do not match the model (a state from another scene).
void ApplyState(const mjModel* m, const hbmpc_msgs::robot_state_t& state, mjData* d);

class PlannedTrace {
 public:
  // Sites sampled along the rollout; missing ones are skipped (another robot or scene).
  explicit PlannedTrace(const mjModel* m,
                        std::vector<std::string> sites = {"imu", "left_hand", "right_hand"});
  ~PlannedTrace();
  PlannedTrace(const PlannedTrace&) = delete;
  PlannedTrace& operator=(const PlannedTrace&) = delete;

  // Rolls `plan` out from `state` for at most horizon_s (and never past the plan's end), one
  // point every sample_s per site. Empty when the plan has run out at the state's time.
  std::vector<Trace> Rollout(const hbmpc_msgs::robot_state_t& state, const plan::Plan& plan,
                             double horizon_s = 1.0, double sample_s = 0.02);

 private:
  const mjModel* model_;
  mjData* data_;
  plan::PlanEvaluator evaluator_;
  std::vector<int> sites_;
};

}  // namespace hbmpc::viewer
