#pragma once
// One episode as the task manager scores it, without any transport: states in, rewards, the
// running score, terminations and re-spawned targets out. The task manager's loop feeds it the
// state stream; the logger's `report` feeds it a log, so both compute the same numbers.
//
// Protocol step n (n ≥ 1) is scored from the state at physics step n · physics_steps_per_reward,
// using the sensordata that state carries (computed by the physics step before it, as
// HumanoidBench reads its rewards); Push under the humanoidbench variant reads the box from the
// state's qpos instead, as the benchmark does (rewards/reward.h). Push rewards use the target this
// episode drew — the one it commanded — not the marker position a state shows, so that the score
// does not depend on when the sim applied a re-spawned target.

#include <mujoco/mujoco.h>

#include <array>
#include <cstdint>
#include <limits>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "rewards/reward.h"
#include "task_manager/protocol.h"
#include "task_manager/walk_schedule.h"

namespace hbmpc::task_manager {

struct EpisodeConfig {
  rewards::TaskKind task = rewards::TaskKind::kStand;
  rewards::RewardVariant reward_variant = rewards::RewardVariant::kHumanoidBench;
  Protocol protocol;
  uint64_t seed = 0;
  double walk_speed = rewards::kWalkSpeed;
  // Walk goals over time (extended protocol); empty: walk_speed along world x throughout.
  std::vector<WalkGoal> walk_schedule;
};

// Matches episode_status_t's ENDED_* constants.
enum class EndedBy : int8_t {
  kNotEnded = 0,
  kTimeLimit = 1,
  kFell = 2,
  kSuccess = 3,
  kStopped = 4,
  kAborted = 5,
  kDiverged = 6,
};
const char* EndedByName(EndedBy e);

// Everything an Episode accumulates from its states. With the EpisodeConfig it is enough to go on
// exactly where the episode was: the task manager checkpoints it (checkpoint.h) so that a restarted
// task manager continues the same episode with the same rewards.
struct EpisodeProgress {
  int64_t env_step = 0;      // protocol steps passed, scored or missed
  int64_t missed = 0;        // protocol steps whose state never arrived
  int64_t target_draws = 0;  // Push targets drawn; the one in force is draw target_draws − 1
  int walk_goal_index = 0;   // the Walk goal in force (index into the schedule)
  double score = 0;
  double squared_velocity_sum = 0;  // Σ over scored steps of the mean squared hinge velocity
  double fall_time = -1;
  double min_pelvis_height = std::numeric_limits<double>::infinity();
  int targets_reached = 0;
  rewards::RewardResult last;
  std::vector<double> rewards;  // one per scored step
  EndedBy ended_by = EndedBy::kNotEnded;
  std::string reason;
};

// Push goals: x ~ U(0.7, 1.0), y ~ U(−0.5, 0.5), z = 1.0, draw k from its own seeded stream.
std::array<double, 3> DrawPushTarget(uint64_t seed, int64_t draw);

class Episode {
 public:
  // Throws std::invalid_argument for a bad protocol, or a walk schedule that is invalid or given
  // to a task other than Walk.
  Episode(const mjModel* m, EpisodeConfig config);

  const EpisodeConfig& config() const { return config_; }
  // The Push goal now in force (drawn at construction, re-drawn at each re-spawn); NaN otherwise.
  const std::array<double, 3>& target() const { return goals_.push_target; }
  // The Walk goal now in force (the schedule's entry for the last scored state; the first before).
  const WalkGoal& walk_goal() const { return walk_schedule_[p_.walk_goal_index]; }

  struct Update {
    bool scored = false;                                    // this state was a protocol step
    bool ended = false;                                     // the episode ended at it
    std::optional<std::array<double, 3>> respawned_target;  // command the sim to move the marker
    std::optional<WalkGoal> new_walk_goal;  // the schedule moved on: tell the planner
  };
  // Feeds the next state of the episode (states must come in physics-step order; states between
  // protocol steps are ignored, states after the end too).
  Update OnState(int64_t physics_step, double time, std::span<const double> qpos,
                 std::span<const double> qvel, std::span<const double> sensordata,
                 std::span<const double> ctrl);

  // Ends the episode from outside (operator stop, a process failure, a diverged sim).
  void End(EndedBy why, const std::string& reason);

  // The episode so far, and going on from a saved one: after Restore(progress()) of an episode
  // with the same config, the same states give bit-identical results. Restore throws
  // std::invalid_argument naming the field when the progress cannot belong to this config.
  const EpisodeProgress& progress() const { return p_; }
  void Restore(EpisodeProgress progress);

  bool ended() const { return p_.ended_by != EndedBy::kNotEnded; }
  EndedBy ended_by() const { return p_.ended_by; }
  const std::string& reason() const { return p_.reason; }
  int64_t env_step() const { return p_.env_step; }
  double score() const { return p_.score; }
  double score_per_1000() const;
  const rewards::RewardResult& last() const { return p_.last; }
  const std::vector<double>& rewards() const { return p_.rewards; }  // one per protocol step
  bool fell() const { return p_.fall_time >= 0; }
  // Lowest pelvis height (qpos[2], m) over the protocol steps: a robot sitting on the floor stays
  // above HumanoidBench's 0.2 m fall line, so fell() alone does not say it stayed up.
  double min_pelvis_height() const { return p_.min_pelvis_height; }
  double fall_time() const { return p_.fall_time; }
  int targets_reached() const { return p_.targets_reached; }
  int64_t reward_steps_missed() const { return p_.missed; }
  // Mean over protocol steps of the mean squared hinge-joint velocity of the robot (rad²/s²).
  double smoothness() const;
  bool success() const { return p_.targets_reached > 0; }

 private:
  // The goals in force follow from the progress (the walk goal index, the Push draws).
  void SetGoalsFromProgress();

  EpisodeConfig config_;
  rewards::Reward reward_;
  rewards::Goals goals_;
  std::vector<WalkGoal> walk_schedule_;
  std::vector<int> robot_hinge_dofs_;
  EpisodeProgress p_;  // all the episode's mutable state, so that a checkpoint misses none
};

}  // namespace hbmpc::task_manager
