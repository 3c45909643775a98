#include "task_manager/server.h"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <stdexcept>

#include "bus/clock.h"
#include "bus/stop_signal.h"
#include "disturbances/message.h"
#include "hbmpc_msgs/episode_command_t.hpp"
#include "hbmpc_msgs/episode_status_t.hpp"
#include "model/fingerprint.h"
#include "rewards/factor_list.h"
#include "state/accept_state.h"
#include "task_manager/checkpoint.h"

namespace hbmpc::task_manager {
namespace {

using hbmpc_msgs::episode_command_t;
using hbmpc_msgs::episode_status_t;

// A peer is presumed dead when silent for this many of its declared heartbeat periods.
constexpr double kMissedHeartbeats = 3.0;

}  // namespace

TaskManager::TaskManager(TaskManagerConfig config, bus::Channels channels, bus::Bus* bus,
                         const mjModel* m)
    : config_(std::move(config)),
      channels_(std::move(channels)),
      bus_(bus),
      model_(m),
      fingerprint_(model::InterfaceFingerprint(m)),
      episode_(m, config_.episode),
      heartbeat_(bus, channels_.heartbeat, "task_manager", config_.heartbeat_period_s,
                 fingerprint_) {
  bus_->Subscribe<hbmpc_msgs::robot_state_t>(
      channels_.state, "state", [this](const auto& msg) { OnState(msg); }, 10000,
      bus::Bus::Publishers::kOne);
  bus_->Subscribe<hbmpc_msgs::heartbeat_t>(channels_.heartbeat, "heartbeat",
                                           [this](const auto& msg) { OnHeartbeat(msg); });
  bus_->Subscribe<hbmpc_msgs::planner_status_t>(
      channels_.planner_status, "planner_status", [this](const auto& msg) { OnPlannerStatus(msg); },
      1000, bus::Bus::Publishers::kOne);
  bus_->Subscribe<hbmpc_msgs::disturbance_t>(
      channels_.disturbance, "disturbance", [this](const auto& msg) { OnDisturbance(msg); }, 1000,
      bus::Bus::Publishers::kOne);
  LoadCheckpoint();
}

TaskManager::~TaskManager() = default;

void TaskManager::LoadCheckpoint() {
  if (config_.checkpoint_path.empty()) return;
  checkpoint_ = std::make_unique<CheckpointWriter>(config_.checkpoint_path);
  const std::optional<Checkpoint> saved = ReadCheckpoint(config_.checkpoint_path);
  if (!saved) return;
  if (saved->episode_id != config_.episode_id) {
    spdlog::info("checkpoint {} is of episode {}, not {}: starting afresh (it will be overwritten)",
                 config_.checkpoint_path, saved->episode_id, config_.episode_id);
    return;
  }
  CheckSameEpisode(*saved, config_, config_.checkpoint_path);
  try {
    episode_.Restore(saved->episode);
  } catch (const std::exception& e) {
    throw std::invalid_argument("checkpoint " + config_.checkpoint_path + ": " + e.what() +
                                " (remove it to start the episode afresh)");
  }
  report_ = saved->report;
  last_state_seq_ = saved->last_state_seq;
  first_state_time_ = saved->first_state_time;
  last_state_time_ = saved->last_state_time;
  resumed_wall_seconds_ = saved->wall_seconds;
  resumed_ = true;
  checkpoint_->Rewrite(*saved);  // continue the file from what was read (without a torn line)
  spdlog::info(
      "resuming episode {} from checkpoint {}: protocol step {}, score {:.3f}, last state {}",
      config_.episode_id, config_.checkpoint_path, episode_.env_step(), episode_.score(),
      last_state_seq_);
}

void TaskManager::SaveCheckpoint() {
  if (config_.checkpoint_path.empty()) return;
  Checkpoint c = CheckpointOf(config_);
  c.episode = episode_.progress();
  c.report = report_;
  c.last_state_seq = last_state_seq_;
  c.first_state_time = first_state_time_;
  c.last_state_time = last_state_time_;
  c.wall_seconds = started_ ? bus::MonotonicSeconds() - started_wall_s_ : 0;
  checkpoint_->Write(c);
}

bool TaskManager::IsPlanner(const std::string& process) const {
  return IsPlannerProcess(process) && std::find(config_.wait_for.begin(), config_.wait_for.end(),
                                                process) != config_.wait_for.end();
}

void TaskManager::AnnounceEpisode() {
  constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  const std::array<double, 3> no_target = {kNaN, kNaN, kNaN};
  // The walk goal in force, for states after the last one scored: what a planner that never
  // missed a command plans for next.
  SendCommand(episode_command_t::SET_TARGET, &no_target, last_state_time_, true);
}

void TaskManager::OnHeartbeat(const hbmpc_msgs::heartbeat_t& msg) {
  const auto known = heartbeats_.find(msg.process);
  const bool new_process = known == heartbeats_.end() || known->second.pid != msg.pid;
  heartbeats_[msg.process] = msg;
  heartbeat_seen_s_[msg.process] = bus::MonotonicSeconds();
  if (new_process && defined_ && IsPlanner(msg.process)) {
    spdlog::info("{} (pid {}) came up mid-episode: sending it the episode definition", msg.process,
                 msg.pid);
    AnnounceEpisode();
  }
}

void TaskManager::OnPlannerStatus(const hbmpc_msgs::planner_status_t& msg) {
  if (!started_ || episode_.ended()) return;
  report_.AddPlannerStatus(msg);
}

void TaskManager::OnDisturbance(const hbmpc_msgs::disturbance_t& msg) {
  if (msg.episode_id != config_.episode_id) {
    bus_->counters().Increment("disturbance_rejected_other_episode");
    return;
  }
  if (const std::string why = disturbances::CheckMessage(msg); !why.empty()) {
    bus_->counters().Increment("disturbance_rejected_inconsistent");
    log_.Warn("disturbance_inconsistent", "rejected a disturbance: " + why);
    return;
  }
  // As the planner statuses: what happened while the episode ran (a lockstep sim steps, and so
  // starts disturbances, only between START and STOP).
  if (!started_ || episode_.ended()) return;
  report_.AddDisturbance(msg);
}

void TaskManager::SendCommand(int8_t command, const std::array<double, 3>* target, double goal_time,
                              bool with_parameters) {
  episode_command_t c{};
  c.utime = bus::WallMicros();
  c.episode_id = config_.episode_id;
  c.command = command;
  c.task = std::string(rewards::TaskKindName(config_.episode.task));
  c.cost = config_.cost;
  c.keyframe = config_.keyframe;
  c.seed = static_cast<int64_t>(config_.episode.seed);
  c.reset_noise = config_.reset_noise;
  const std::array<double, 3> t = target ? *target : episode_.target();
  std::copy(t.begin(), t.end(), c.target);
  c.walk_speed = episode_.walk_goal().speed;
  c.walk_direction = episode_.walk_goal().direction_rad();
  c.goal_time = goal_time;
  if (command == episode_command_t::RESET || with_parameters) {
    for (const auto& [name, value] : config_.cost_parameters) {
      c.param_names.push_back(name);
      c.param_values.push_back(value);
    }
    c.num_params = static_cast<int32_t>(c.param_names.size());
  }
  bus_->Publish(channels_.episode_command, &c);
}

void TaskManager::PublishStatus(int64_t state_seq, int64_t state_utime) {
  episode_status_t s{};
  s.utime = state_utime;
  s.episode_id = config_.episode_id;
  s.state_seq = state_seq;
  s.phase = episode_.ended()
                ? episode_status_t::PHASE_ENDED
                : (started_ ? episode_status_t::PHASE_RUNNING : episode_status_t::PHASE_IDLE);
  s.ended_by = static_cast<int8_t>(episode_.ended_by());
  s.reason = episode_.reason();
  s.task = std::string(rewards::TaskKindName(config_.episode.task));
  s.protocol = ProtocolName(config_.episode.protocol.kind);
  s.cost = config_.cost;
  s.planner = report_.planner;
  s.reward_variant = std::string(rewards::RewardVariantName(config_.episode.reward_variant));
  s.env_step = episode_.env_step();
  s.num_env_steps = config_.episode.protocol.num_rewards;
  s.reward = episode_.last().reward;
  s.score = episode_.score();
  s.walk_speed = episode_.walk_goal().speed;
  s.walk_direction = episode_.walk_goal().direction_rad();
  const auto factors = rewards::ListFactors(config_.episode.task, episode_.last());
  s.num_factors = static_cast<int32_t>(factors.names.size());
  s.factor_names = factors.names;
  s.factor_values = factors.values;
  std::copy(episode_.target().begin(), episode_.target().end(), s.target);
  s.targets_reached = episode_.targets_reached();
  s.fell = episode_.fell();
  s.fall_time = episode_.fall_time();
  bus_->Publish(channels_.episode_status, &s);
}

void TaskManager::OnState(const hbmpc_msgs::robot_state_t& msg) {
  if (msg.episode_id != config_.episode_id) return;
  if (!state::AcceptState(msg, model_, fingerprint_, &bus_->counters(), &log_)) return;
  // The benchmark scores the true state: an estimate published on the state channel (an estimator
  // misconfigured onto the sim's channel) must neither be scored nor pass for the sim's answer to
  // the reset.
  if (msg.source != hbmpc_msgs::robot_state_t::SOURCE_SIM_TRUTH) {
    bus_->counters().Increment("state_rejected_not_truth");
    log_.Warn("state_not_truth",
              "rejected a state on " + channels_.state + " that is not the sim's truth (source " +
                  std::to_string(msg.source) + "): the score is the true state's");
    return;
  }
  reset_seen_ = true;
  if (!started_ || episode_.ended()) return;
  if (msg.seq == last_state_seq_) {  // a lockstep re-send: acknowledge again
    if (msg.awaiting_plan) PublishStatus(msg.seq, msg.utime);
    return;
  }
  if (msg.seq < last_state_seq_) {
    bus_->counters().Increment("state_out_of_order");
    return;
  }
  if (last_state_seq_ >= 0) report_.state_gaps += msg.seq - last_state_seq_ - 1;
  last_state_seq_ = msg.seq;
  ++report_.messages["state"];
  if (first_state_time_ < 0) first_state_time_ = msg.time;
  last_state_time_ = msg.time;

  if (msg.diverged) {
    episode_.End(EndedBy::kDiverged, "the simulation diverged");
  } else {
    const Episode::Update update =
        episode_.OnState(msg.physics_step, msg.time, msg.qpos, msg.qvel, msg.sensordata, msg.ctrl);
    if (update.respawned_target) {
      SendCommand(episode_command_t::SET_TARGET, &*update.respawned_target);
      spdlog::info("target reached ({} so far); next target ({:.3f}, {:.3f}, {:.3f})",
                   episode_.targets_reached(), (*update.respawned_target)[0],
                   (*update.respawned_target)[1], (*update.respawned_target)[2]);
    }
    if (update.new_walk_goal) {
      // Before the status: in lockstep the sim steps on only after the status, so the planner has
      // the new goal before the next state, the first it plans for with it (goal_time).
      SendCommand(episode_command_t::SET_TARGET, nullptr, msg.time);
      spdlog::info("walk goal from t = {:.3f} s: {:.3f} m/s at {:.1f} deg", msg.time,
                   update.new_walk_goal->speed, update.new_walk_goal->direction_deg);
    }
    // Saved after the commands and before the status: a restarted task manager never leaves out a
    // command of a state that the sim has been allowed to step past.
    if (update.scored || episode_.ended()) SaveCheckpoint();
    // The STOP before the status too: a lockstep sim steps on as soon as the status acknowledges
    // its state, and stepped one more planning step past the end when the STOP came second.
    if (episode_.ended()) SendCommand(episode_command_t::STOP);
    if (update.scored || msg.awaiting_plan) PublishStatus(msg.seq, msg.utime);
    if (episode_.reward_steps_missed() > 0) {
      log_.Warn("missed", std::to_string(episode_.reward_steps_missed()) +
                              " protocol steps had no state (the sim must publish at least every " +
                              std::to_string(config_.episode.protocol.physics_steps_per_reward) +
                              " physics steps)");
    }
  }
  if (msg.diverged) {
    SaveCheckpoint();
    SendCommand(episode_command_t::STOP);
  }
}

bool TaskManager::SimSilent() const {
  const auto it = heartbeats_.find("sim_server");
  if (it == heartbeats_.end()) return false;
  const double silent = bus::MonotonicSeconds() - heartbeat_seen_s_.at("sim_server");
  return silent > kMissedHeartbeats * std::max(it->second.period_s, 0.05);
}

bool TaskManager::WaitForProcesses() {
  const double deadline = bus::MonotonicSeconds() + config_.ready_timeout_s;
  auto all_up = [&] {
    return std::all_of(config_.wait_for.begin(), config_.wait_for.end(),
                       [&](const std::string& p) { return heartbeats_.count(p) > 0; });
  };
  while (!all_up()) {
    if (bus::StopRequested() || bus::MonotonicSeconds() > deadline) return false;
    bus_->HandleFor(0.05);
    heartbeat_.Tick(hbmpc_msgs::heartbeat_t::STARTING, "waiting for peers");
  }
  return true;
}

int TaskManager::Run() {
  heartbeat_.Publish(hbmpc_msgs::heartbeat_t::STARTING, "waiting for peers");
  if (!WaitForProcesses()) {
    std::string missing;
    for (const auto& p : config_.wait_for) {
      if (!heartbeats_.count(p)) missing += (missing.empty() ? "" : ", ") + p;
    }
    report_.reason = "no heartbeat from " + missing + " within " +
                     std::to_string(config_.ready_timeout_s) + " s";
    spdlog::error("{}", report_.reason);
    return 1;
  }
  if (resumed_) {
    started_ = true;
    defined_ = true;
    started_wall_s_ = bus::MonotonicSeconds() - resumed_wall_seconds_;
    // A planner restarted while this process was down has not heard of the cost parameters.
    AnnounceEpisode();
    if (episode_.ended()) {
      SendCommand(episode_command_t::STOP);
    } else {
      SendCommand(episode_command_t::START);  // a no-op for a running sim; resumes a stopped one
    }
    spdlog::info("episode {} resumed at protocol step {} of {}", config_.episode_id,
                 episode_.env_step(), config_.episode.protocol.num_rewards);
  } else {
    // Reset, and repeat the reset until the sim shows a state of the new episode.
    double sent = -1e300;
    const double deadline = bus::MonotonicSeconds() + config_.ready_timeout_s;
    while (!reset_seen_) {
      if (bus::StopRequested() || bus::MonotonicSeconds() > deadline) {
        report_.reason = "sim_server did not answer the reset";
        spdlog::error("{}", report_.reason);
        return 1;
      }
      if (bus::MonotonicSeconds() - sent > 1.0) {
        SendCommand(episode_command_t::RESET);
        defined_ = true;
        sent = bus::MonotonicSeconds();
      }
      bus_->HandleFor(0.05);
    }
    started_ = true;
    started_wall_s_ = bus::MonotonicSeconds();
    SaveCheckpoint();  // a restart from here on must not reset the sim again
    SendCommand(episode_command_t::START);
    spdlog::info("episode {} started: {} / {} protocol, {} steps", config_.episode_id,
                 rewards::TaskKindName(config_.episode.task),
                 ProtocolName(config_.episode.protocol.kind), config_.episode.protocol.num_rewards);
  }

  while (!episode_.ended()) {
    if (bus::StopRequested()) {
      episode_.End(EndedBy::kStopped, "stopped by a signal");
      SendCommand(episode_command_t::STOP);
      break;
    }
    bus_->HandleFor(0.05);
    heartbeat_.Tick(hbmpc_msgs::heartbeat_t::RUNNING, "episode running");
    if (SimSilent()) {
      episode_.End(EndedBy::kAborted, "sim_server went silent (no heartbeat for " +
                                          std::to_string(kMissedHeartbeats) + " periods)");
    }
  }
  PublishStatus(last_state_seq_, static_cast<int64_t>(last_state_time_ * 1e6));
  report_.wall_seconds = bus::MonotonicSeconds() - started_wall_s_;
  report_.sim_seconds = last_state_time_ - first_state_time_;
  if (report_.wall_seconds > 0)
    report_.realtime_factor = report_.sim_seconds / report_.wall_seconds;
  report_.carried_out = episode_.ended_by() != EndedBy::kAborted;
  report_.reason = episode_.reason();
  heartbeat_.Publish(hbmpc_msgs::heartbeat_t::STOPPING, "episode ended: " + episode_.reason());
  spdlog::info("episode ended ({}): score {:.3f} over {} steps", EndedByName(episode_.ended_by()),
               episode_.score(), episode_.env_step());
  return report_.carried_out ? 0 : 1;
}

}  // namespace hbmpc::task_manager
