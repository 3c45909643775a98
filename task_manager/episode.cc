#include "task_manager/episode.h"

#include <algorithm>
#include <stdexcept>

#include "random/rng.h"

namespace hbmpc::task_manager {

using tasks::humanoidbench::Fell;
using tasks::humanoidbench::TaskKind;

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
  goals_.walk_speed = walk_schedule_[0].speed;
  goals_.walk_direction = walk_schedule_[0].direction_rad();
  if (config_.task == TaskKind::kPush) goals_.push_target = DrawPushTarget(config_.seed, target_draws_++);
  // The robot's hinges: every hinge joint of the model (the Push box is a free joint).
  for (int j = 0; j < m->njnt; ++j) {
    if (m->jnt_type[j] == mjJNT_HINGE) robot_hinge_dofs_.push_back(m->jnt_dofadr[j]);
  }
  if (config_.protocol.physics_steps_per_reward < 1 || config_.protocol.num_rewards < 1) {
    throw std::invalid_argument("a protocol needs physics_steps_per_reward >= 1 and num_rewards >= 1");
  }
}

double Episode::score_per_1000() const {
  return env_step_ == 0 ? 0 : score_ * 1000.0 / static_cast<double>(env_step_);
}

double Episode::smoothness() const {
  return env_step_ == 0 ? 0 : squared_velocity_sum_ / static_cast<double>(env_step_);
}

void Episode::End(EndedBy why, const std::string& reason) {
  if (ended()) return;
  ended_by_ = why;
  reason_ = reason;
}

Episode::Update Episode::OnState(int64_t physics_step, double time, std::span<const double> qpos,
                                 std::span<const double> qvel,
                                 std::span<const double> sensordata,
                                 std::span<const double> ctrl) {
  Update update;
  const int cadence = config_.protocol.physics_steps_per_reward;
  if (ended() || physics_step <= 0 || physics_step % cadence != 0) return update;
  const int64_t step = physics_step / cadence;
  if (step <= env_step_) return update;  // a repeat
  missed_ += step - env_step_ - 1;       // protocol steps whose state never arrived
  env_step_ = step;
  update.scored = true;

  // The sim's clock adds dt step by step, so 8 s may read 7.999999999999998: a goal starts at the
  // first state within a microsecond of its time or past it.
  const int walk_goal = WalkGoalIndexAt(walk_schedule_, time + 1e-6);
  if (walk_goal != walk_goal_index_) {
    walk_goal_index_ = walk_goal;
    goals_.walk_speed = walk_schedule_[walk_goal].speed;
    goals_.walk_direction = walk_schedule_[walk_goal].direction_rad();
    update.new_walk_goal = walk_schedule_[walk_goal];
  }
  last_ = reward_.Compute(sensordata, ctrl, goals_);
  score_ += last_.reward;
  rewards_.push_back(last_.reward);
  double squared = 0;
  for (int dof : robot_hinge_dofs_) squared += qvel[dof] * qvel[dof];
  squared_velocity_sum_ += squared / static_cast<double>(robot_hinge_dofs_.size());

  min_pelvis_height_ = std::min(min_pelvis_height_, qpos[2]);
  if (fall_time_ < 0 && Fell(qpos)) fall_time_ = time;
  const bool push = config_.task == TaskKind::kPush;
  if (push && last_.success()) {
    ++targets_reached_;
    if (config_.protocol.end_on_success) {
      End(EndedBy::kSuccess, "the box reached the target");
    } else if (config_.protocol.respawn_targets) {
      goals_.push_target = DrawPushTarget(config_.seed, target_draws_++);
      update.respawned_target = goals_.push_target;
    }
  }
  if (!push && fell() && config_.protocol.end_on_fall) {
    End(EndedBy::kFell, "the pelvis fell below 0.2 m");
  }
  if (!ended() && env_step_ >= config_.protocol.num_rewards) {
    End(EndedBy::kTimeLimit, "episode length reached");
  }
  update.ended = ended();
  return update;
}

}  // namespace hbmpc::task_manager
