#pragma once
// HumanoidBench's per-step rewards for h1-stand, h1-walk and h1-push, as one pure function of
// sensordata (and ctrl, for the mjpc_port variant) and the task's goals. The planner's `hb` cost
// term (r_max − r) and the task manager's score both call Reward::Compute, so the two cannot drift.
//
// Formulas (tolerance() is dm_control's, tolerance.h; defaults gaussian, value_at_margin
// 0.1):
//   standing      = tolerance(head_z, (1.65, ∞), margin 0.4125)
//   upright       = tolerance(torso_zaxis_z, (0.9, ∞), margin 1.9, linear, 0)
//   stand_reward  = standing · upright
//   small_control = (4 + mean_i tolerance(f_i, (0, 0), margin 10, quadratic, v)) / 5
//   Stand: dont_move = mean over (vx, vy) of tolerance(com_vel, (0, 0), margin 2)
//          r = small_control · stand_reward · dont_move
//   Walk:  move = (5 · tolerance(v∥, (v*, ∞), margin v*, linear, 0) + 1) / 6, v∥ the COM
//          velocity along the goal direction (HumanoidBench: world x, v∥ = vx)
//          r = small_control · stand_reward · move
//   Push:  goal_dist = ‖box − target‖, hand_dist = ‖left_hand − box‖ (left hand only)
//          success = [goal_dist < 0.05];  r = −0.1 · hand_dist − goal_dist + 1000 · success
// com_vel is the pelvis subtree's linear velocity (the whole robot, not the push box).
//
// Variants (what f_i and v are in small_control):
//   humanoidbench: f_i = actuator force (N·m) from the `<actuator>_force` sensors, v = 0.
//   mjpc_port:     f_i = ctrl_i (the servo target, rad), v = 0.1, as the paper's port computed it.
//     Assumptions, since only that difference is documented: margin 10, the quadratic sigmoid, the
//     (0, 0) bounds, the mean over all actuators and (4 + mean)/5 are kept; every other factor
//     and constant is unchanged. Because |ctrl| ≤ 4.45 rad ≪ 10, this small_control stays within
//     [0.96, 1] (≈ 0.9998 at `home`): in the port it barely penalises anything.
//
// Sensordata must be what MuJoCo computed at the state being scored; HumanoidBench scores the
// sensordata of the last physics step of a control step (one physics step behind qpos).
// Where Push reads the box (the score's Compute, with qpos):
//   humanoidbench: from qpos of the box's free joint after the last physics step, as the benchmark
//     reads `data.qpos` after stepping; the hand still from sensordata (site_xpos, computed at the
//     start of that step). goal_dist, hand_dist, the success bonus and the end of the episode all
//     use this reading.
//   mjpc_port: from the box_pos sensor, one physics step earlier, as the port's residual read it.
// A box moving at v m/s makes the two readings differ by v · 0.002 m in goal_dist (≈ 2e-3 at
// 1 m/s), and a box that crosses 5 cm in the last physics step succeeds one step earlier under
// humanoidbench.
// Thread-safety: every const member may be called from many threads at once; Compute does not
// allocate.

#include <mujoco/mujoco.h>

#include <array>
#include <limits>
#include <span>
#include <string_view>

#include "rewards/sensor_map.h"
#include "rewards/task_kind.h"

namespace hbmpc::rewards {

inline constexpr double kStandHeight = 1.65;
inline constexpr double kWalkSpeed = 1.0;
inline constexpr double kRunSpeed = 5.0;
// Stand/Walk end when the pelvis (qpos[2], the free joint's z) drops below this.
inline constexpr double kFallHeight = 0.2;
inline constexpr double kPushSuccessDistance = 0.05;
inline constexpr double kPushSuccessBonus = 1000.0;

enum class Factor {
  kStanding,
  kUpright,
  kStandReward,
  kSmallControl,
  kDontMove,
  kMove,
  kGoalDist,
  kHandDist,
  kSuccess,
};
inline constexpr int kNumFactors = 9;

// "standing", "upright", "stand_reward", "small_control", "dont_move", "move", "goal_dist",
// "hand_dist", "success".
std::string_view FactorName(Factor factor);

// The factors a task's reward is built from, in this order:
//   Stand: standing, upright, stand_reward, small_control, dont_move
//   Walk:  standing, upright, stand_reward, small_control, move
//   Push:  goal_dist, hand_dist, success
std::span<const Factor> TaskFactors(TaskKind kind);

// Largest reward of one step: 1 for Stand and Walk, 1000 (the success bonus) for Push. The
// planner's hb residual is r_max − r.
double MaxReward(TaskKind kind);

struct Goals {
  // Walk's target forward speed v* (m/s); must be > 0. kRunSpeed gives h1-run.
  double walk_speed = kWalkSpeed;
  // Walk's goal direction (rad, counter-clockwise from world x). HumanoidBench has only 0; the
  // extended protocol's schedule turns it, and the move factor then reads the speed along it.
  double walk_direction = 0.0;
  // Push goal (world, m). NaN until the task draws one; Compute refuses a NaN target.
  std::array<double, 3> push_target = {std::numeric_limits<double>::quiet_NaN(),
                                       std::numeric_limits<double>::quiet_NaN(),
                                       std::numeric_limits<double>::quiet_NaN()};
};

struct RewardResult {
  double reward = 0;
  // Indexed by Factor; NaN for factors the task does not use. success is 1 or 0.
  std::array<double, kNumFactors> factors{};

  double operator[](Factor factor) const { return factors[static_cast<int>(factor)]; }
  bool success() const { return (*this)[Factor::kSuccess] == 1.0; }
};

class Reward {
 public:
  // Resolves the task's sensors (throws std::runtime_error naming any missing one).
  Reward(const mjModel* m, TaskKind kind, RewardVariant variant = RewardVariant::kHumanoidBench);

  TaskKind kind() const { return kind_; }
  RewardVariant variant() const { return variant_; }
  const SensorMap& sensors() const { return sensors_; }
  double max_reward() const { return MaxReward(kind_); }

  // The score of a step, as HumanoidBench computes it from the state after the step: qpos (nq
  // values) is that state, sensordata (nsensordata values) was computed at the start of the step
  // (robot_state_t carries both so). ctrl: nu values, read only by the mjpc_port variant (may be
  // empty otherwise). qpos is read only by Push under humanoidbench, for the box (may be empty
  // otherwise). Throws std::invalid_argument on a size mismatch, a walk speed ≤ 0 or a NaN push
  // target. NaN inputs give a NaN reward.
  RewardResult Compute(std::span<const double> sensordata, std::span<const double> ctrl,
                       std::span<const double> qpos, const Goals& goals) const;

  // Every input from sensordata, the box from its box_pos sensor: for a sensordata and a qpos of
  // the same state (a rollout step's x_t, or mj_forward), where the sensor equals the box's qpos
  // bit for bit (a free body's xpos is copied from qpos). The planner's hb term calls this one.
  RewardResult Compute(std::span<const double> sensordata, std::span<const double> ctrl,
                       const Goals& goals) const;

  // Whether the episode ends at this step. Stand/Walk: the pelvis fell (Fell(qpos)); Push: the
  // result is a success (a fall does not end a Push episode).
  bool Terminated(std::span<const double> qpos, const RewardResult& result) const;

 private:
  double SmallControl(std::span<const double> sensordata, std::span<const double> ctrl) const;
  // Throws std::invalid_argument when sensordata (or, for mjpc_port, ctrl) has the wrong size.
  void CheckSizes(std::span<const double> sensordata, std::span<const double> ctrl) const;
  // Sizes checked. box: the box position to score Push with (3 values); unused by Stand and Walk.
  RewardResult ComputeWithBox(std::span<const double> sensordata, std::span<const double> ctrl,
                              const double* box, const Goals& goals) const;

  TaskKind kind_;
  RewardVariant variant_;
  SensorMap sensors_;
};

// Pelvis height qpos[2] below kFallHeight (the robot's free joint must come first in qpos).
bool Fell(std::span<const double> qpos);

}  // namespace hbmpc::rewards
