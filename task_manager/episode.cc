#include "task_manager/episode.h"

#include <algorithm>
#include <stdexcept>

#include "random/rng.h"

namespace hbmpc::task_manager {

using rewards::Fell;
using rewards::TaskKind;

const char* EndedByName(EndedBy e) {
  switch (e) {
    case EndedBy::kNotEnded:
      return "not_ended";
    case EndedBy::kTimeLimit:
      return "time_limit";
    case EndedBy::kFell:
      return "fell";
    case EndedBy::kSuccess:
      return "success";
    case EndedBy::kStopped:
      return "stopped";
    case EndedBy::kAborted:
      return "aborted";
    case EndedBy::kDiverged:
      return "diverged";
  }
  return "?";
}

std::array<double, 3> DrawPushTarget(uint64_t seed, int64_t draw) {
  // Stream 1'000'000 + k: away from the streams other consumers derive from the same seed.
  random::Rng rng(random::DeriveSeed(seed, 1'000'000 + static_cast<uint64_t>(draw)));
  const double x = rng.Uniform(0.7, 1.0);
  const double y = rng.Uniform(-0.5, 0.5);
  return {x, y, 1.0};
}

Episode::Episode(const mjModel* m, EpisodeConfig config)
    : config_(config), reward_(m, config.task, config.reward_variant) {
  if (!config_.walk_schedule.empty() && config_.task != TaskKind::kWalk) {
    throw std::invalid_argument("a walk schedule needs the walk task");
  }
  walk_schedule_ = config_.walk_schedule.empty()
                       ? std::vector<WalkGoal>{WalkGoal{0.0, config_.walk_speed, 0.0}}
                       : config_.walk_schedule;
  ValidateWalkSchedule(walk_schedule_);
  if (config_.task == TaskKind::kPush) p_.target_draws = 1;
  SetGoalsFromProgress();
  // The robot's hinges: every hinge joint of the model (the Push box is a free joint).
  for (int j = 0; j < m->njnt; ++j) {
    if (m->jnt_type[j] == mjJNT_HINGE) robot_hinge_dofs_.push_back(m->jnt_dofadr[j]);
  }
  if (config_.protocol.physics_steps_per_reward < 1 || config_.protocol.num_rewards < 1) {
    throw std::invalid_argument(
        "a protocol needs physics_steps_per_reward >= 1 and num_rewards >= 1");
  }
}

void Episode::SetGoalsFromProgress() {
  const WalkGoal& walk = walk_schedule_[p_.walk_goal_index];
  goals_.walk_speed = walk.speed;
  goals_.walk_direction = walk.direction_rad();
  if (config_.task == TaskKind::kPush) {
    goals_.push_target = DrawPushTarget(config_.seed, p_.target_draws - 1);
  }
}

void Episode::Restore(EpisodeProgress progress) {
  auto bad = [](const std::string& what) {
    throw std::invalid_argument("episode progress: " + what);
  };
  if (progress.env_step < 0 || progress.env_step > config_.protocol.num_rewards) {
    bad("env_step " + std::to_string(progress.env_step) + " is outside [0, " +
        std::to_string(config_.protocol.num_rewards) + "], the protocol's length");
  }
  if (progress.missed < 0 ||
      static_cast<int64_t>(progress.rewards.size()) + progress.missed != progress.env_step) {
    bad("rewards (" + std::to_string(progress.rewards.size()) + ") plus missed steps (" +
        std::to_string(progress.missed) + ") must equal env_step (" +
        std::to_string(progress.env_step) + ")");
  }
  if (progress.walk_goal_index < 0 ||
      progress.walk_goal_index >= static_cast<int>(walk_schedule_.size())) {
    bad("walk_goal_index " + std::to_string(progress.walk_goal_index) + " is not an entry of the " +
        std::to_string(walk_schedule_.size()) + "-entry walk schedule");
  }
  const bool push = config_.task == TaskKind::kPush;
  if (push ? progress.target_draws < 1 : progress.target_draws != 0) {
    bad("target_draws " + std::to_string(progress.target_draws) +
        (push ? " must be >= 1 for Push" : " must be 0 for a task without targets"));
  }
  if (progress.targets_reached < 0) bad("targets_reached must be >= 0");
  p_ = std::move(progress);
  SetGoalsFromProgress();
}

double Episode::score_per_1000() const {
  return p_.env_step == 0 ? 0 : p_.score * 1000.0 / static_cast<double>(p_.env_step);
}

double Episode::smoothness() const {
  return p_.env_step == 0 ? 0 : p_.squared_velocity_sum / static_cast<double>(p_.env_step);
}

void Episode::End(EndedBy why, const std::string& reason) {
  if (ended()) return;
  p_.ended_by = why;
  p_.reason = reason;
}

Episode::Update Episode::OnState(int64_t physics_step, double time, std::span<const double> qpos,
                                 std::span<const double> qvel, std::span<const double> sensordata,
                                 std::span<const double> ctrl) {
  Update update;
  const int cadence = config_.protocol.physics_steps_per_reward;
  if (ended() || physics_step <= 0 || physics_step % cadence != 0) return update;
  const int64_t step = physics_step / cadence;
  if (step <= p_.env_step) return update;  // a repeat
  p_.missed += step - p_.env_step - 1;     // protocol steps whose state never arrived
  p_.env_step = step;
  update.scored = true;

  // The sim's clock adds dt step by step, so 8 s may read 7.999999999999998: a goal starts at the
  // first state within a microsecond of its time or past it.
  const int walk_goal = WalkGoalIndexAt(walk_schedule_, time + 1e-6);
  if (walk_goal != p_.walk_goal_index) {
    p_.walk_goal_index = walk_goal;
    SetGoalsFromProgress();
    update.new_walk_goal = walk_schedule_[walk_goal];
  }
  p_.last = reward_.Compute(sensordata, ctrl, qpos, goals_);
  p_.score += p_.last.reward;
  p_.rewards.push_back(p_.last.reward);
  double squared = 0;
  for (int dof : robot_hinge_dofs_) squared += qvel[dof] * qvel[dof];
  p_.squared_velocity_sum += squared / static_cast<double>(robot_hinge_dofs_.size());

  p_.min_pelvis_height = std::min(p_.min_pelvis_height, qpos[2]);
  if (p_.fall_time < 0 && Fell(qpos)) p_.fall_time = time;
  const bool push = config_.task == TaskKind::kPush;
  if (push && p_.last.success()) {
    ++p_.targets_reached;
    if (config_.protocol.end_on_success) {
      End(EndedBy::kSuccess, "the box reached the target");
    } else if (config_.protocol.respawn_targets) {
      ++p_.target_draws;
      SetGoalsFromProgress();
      update.respawned_target = goals_.push_target;
    }
  }
  if (!push && fell() && config_.protocol.end_on_fall) {
    End(EndedBy::kFell, "the pelvis fell below 0.2 m");
  }
  if (!ended() && p_.env_step >= config_.protocol.num_rewards) {
    End(EndedBy::kTimeLimit, "episode length reached");
  }
  update.ended = ended();
  return update;
}

}  // namespace hbmpc::task_manager
