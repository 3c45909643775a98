#include "sim_server/server.h"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>
#include <ctime>
#include <stdexcept>
#include <utility>

#include "bus/clock.h"
#include "bus/stop_signal.h"
#include "disturbances/message.h"
#include "disturbances/spec_json.h"
#include "hbmpc_msgs/heartbeat_t.hpp"
#include "hbmpc_msgs/robot_state_t.hpp"

namespace hbmpc::sim_server {
namespace {

constexpr size_t kLatencyRing = 4096;

bool Finite(double x) { return std::isfinite(x); }

// The sim thread's own CPU time: what sensors cost the sim, without the time another process on a
// busy machine held the core.
double ThreadCpuSeconds() {
  timespec ts;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

}  // namespace

Clock ParseClock(const std::string& name) {
  if (name == "lockstep") return Clock::kLockstep;
  if (name == "realtime") return Clock::kRealtime;
  if (name == "free") return Clock::kFree;
  throw std::invalid_argument("clock '" + name + "' is not one of lockstep, realtime, free");
}

const char* ClockName(Clock clock) {
  switch (clock) {
    case Clock::kLockstep:
      return "lockstep";
    case Clock::kRealtime:
      return "realtime";
    case Clock::kFree:
      return "free";
  }
  return "?";
}

SimServer::SimServer(ServerConfig config, bus::Channels channels, bus::Bus* bus, Simulation* sim)
    : config_(std::move(config)),
      channels_(std::move(channels)),
      bus_(bus),
      sim_(sim),
      heartbeat_(bus, channels_.heartbeat, "sim_server", config_.heartbeat_period_s,
                 sim->fingerprint()),
      published_at_(kLatencyRing, {-1, 0.0}) {
  if (config_.plan_every < 1) throw std::invalid_argument("plan_every must be >= 1");
  if (config_.publish_every < 1) throw std::invalid_argument("publish_every must be >= 1");
  if (!(config_.realtime_rate > 0)) throw std::invalid_argument("realtime_rate must be > 0");
  // Room for bursts (a restarted planner, a flood of bad messages) while a step runs; bounded.
  bus_->Subscribe<hbmpc_msgs::plan_t>(
      channels_.plan, "plan", [this](const auto& msg) { OnPlan(msg); }, 500,
      bus::Bus::Publishers::kOne);
  bus_->Subscribe<hbmpc_msgs::episode_command_t>(
      channels_.episode_command, "command", [this](const auto& msg) { OnCommand(msg); }, 500);
  if (config_.wait_for_episode_status) {
    bus_->Subscribe<hbmpc_msgs::episode_status_t>(
        channels_.episode_status, "episode_status",
        [this](const auto& msg) { OnEpisodeStatus(msg); });
  }
  if (config_.publish_sensors) {
    sensor_reader_.emplace(sim_->model());
    sensor_noise_.emplace(config_.sensor_noise, sim_->model()->opt.timestep);
    bus_->counters().Increment("sensors_published", 0);
    bus_->counters().Increment("sensors_dropped", 0);
    ReadSensors(false);
  }
}

void SimServer::OnEpisodeStatus(const hbmpc_msgs::episode_status_t& msg) {
  if (msg.episode_id != sim_->episode_id() || awaited_state_seq_ < 0) return;
  if (msg.state_seq >= awaited_state_seq_ && msg.state_seq <= last_state_seq_) {
    boundary_acknowledged_ = true;
  }
}

bool SimServer::BoundaryReleased() const {
  return boundary_answered_ && (!config_.wait_for_episode_status || boundary_acknowledged_);
}

void SimServer::OnPlan(const hbmpc_msgs::plan_t& msg) {
  PlanDecision decision;
  // A plan claiming to answer a state not yet published would make every real plan look stale.
  if (msg.answers_state_seq > last_state_seq_ || msg.answers_state_seq < 0) {
    decision.reason = "unknown_state";
    decision.detail = "plan answers state " + std::to_string(msg.answers_state_seq) +
                      ", the newest state published is " + std::to_string(last_state_seq_);
  } else if (config_.clock == Clock::kLockstep && config_.plan_delay_steps > 0) {
    ValidatedPlan validated;
    decision = sim_->ValidatePlan(msg, &validated);
    if (decision.accepted) {
      delayed_plans_.emplace_back(sim_->physics_step() + config_.plan_delay_steps,
                                  std::move(validated));
    }
  } else {
    decision = sim_->OfferPlan(msg);
  }
  if (!decision.accepted) {
    bus_->counters().Increment("plan_rejected_" + decision.reason);
    log_.Warn("plan_" + decision.reason,
              "rejected a plan (" + decision.reason + "): " + decision.detail);
    return;
  }
  bus_->counters().Increment("plan_accepted");
  if (msg.answers_state_seq == awaited_state_seq_) boundary_answered_ = true;
}

void SimServer::OnCommand(const hbmpc_msgs::episode_command_t& msg) {
  auto reject = [&](const std::string& reason, const std::string& detail) {
    bus_->counters().Increment("command_rejected_" + reason);
    log_.Warn("command_" + reason, "rejected an episode command: " + detail);
  };
  // Every command but RESET acts on the episode the sim was reset for, and names it.
  using Command = hbmpc_msgs::episode_command_t;
  if ((msg.command == Command::START || msg.command == Command::STOP ||
       msg.command == Command::SET_TARGET) &&
      msg.episode_id != sim_->episode_id()) {
    return reject("other_episode", "command " + std::to_string(msg.command) + " for episode " +
                                       std::to_string(msg.episode_id) +
                                       " but the sim was reset for " +
                                       std::to_string(sim_->episode_id()));
  }
  switch (msg.command) {
    case hbmpc_msgs::episode_command_t::RESET: {
      if (!Finite(msg.reset_noise) || msg.reset_noise < 0 || msg.reset_noise > 1) {
        return reject("bad_value", "reset_noise must be finite and in [0, 1], got " +
                                       std::to_string(msg.reset_noise));
      }
      ResetRequest request{.episode_id = msg.episode_id,
                           .keyframe = msg.keyframe.empty() ? "home" : msg.keyframe,
                           .seed = static_cast<uint64_t>(msg.seed),
                           .noise = msg.reset_noise};
      if (sim_->has_target()) {
        if (!std::all_of(msg.target, msg.target + 3, Finite)) {
          return reject("bad_value", "target must be finite");
        }
        request.target = std::array<double, 3>{msg.target[0], msg.target[1], msg.target[2]};
      }
      try {
        DoReset(request);
      } catch (const std::exception& e) {
        return reject("bad_value", e.what());
      }
      break;
    }
    case hbmpc_msgs::episode_command_t::START:
      if (!running_) run_started_s_ = bus::MonotonicSeconds();
      running_ = true;
      break;
    case hbmpc_msgs::episode_command_t::STOP:
      if (running_) summary_.wall_seconds += bus::MonotonicSeconds() - run_started_s_;
      running_ = false;
      break;
    case hbmpc_msgs::episode_command_t::SET_TARGET:
      // All NaN: the command moves only goals the sim does not hold (Walk's speed and direction).
      if (std::all_of(msg.target, msg.target + 3, [](double v) { return std::isnan(v); })) break;
      if (!sim_->has_target()) return reject("no_target", "this scene has no target marker");
      if (!std::all_of(msg.target, msg.target + 3, Finite)) {
        return reject("bad_value", "target must be finite");
      }
      sim_->SetTarget({msg.target[0], msg.target[1], msg.target[2]});
      break;
    default:
      return reject("unknown_command",
                    "command " + std::to_string(msg.command) +
                        " is not RESET (1), START (2), STOP (3) or SET_TARGET (4)");
  }
  bus_->counters().Increment("command_accepted");
  if (!running_) PublishState(false);
}

void SimServer::DoReset(const ResetRequest& request) {
  if (running_) summary_.wall_seconds += bus::MonotonicSeconds() - run_started_s_;
  sim_->Reset(request);
  if (sensor_reader_) {
    sensor_noise_->Reset(request.seed);
    ReadSensors(false);
  }
  running_ = false;
  awaited_state_seq_ = -1;
  boundary_answered_ = false;
  last_applied_plan_ = -1;
  delayed_plans_.clear();
  spdlog::info("reset: episode {}, keyframe '{}', seed {}, noise {}", request.episode_id,
               request.keyframe, request.seed, request.noise);
  if (sim_->has_plant()) {
    plant_drawn_ = true;
    plant_episode_id_ = request.episode_id;
    plant_seed_ = request.seed;
    spdlog::info("plant: episode {}, seed {}: {}", request.episode_id, request.seed,
                 plant::Describe(sim_->plant()).dump());
  }
}

const hbmpc_msgs::robot_state_t& SimServer::PublishState(bool awaiting_plan) {
  hbmpc_msgs::robot_state_t& msg = last_state_;
  sim_->FillState(&msg);
  msg.awaiting_plan = awaiting_plan;
  msg.publish_wall_utime = bus::WallMicros();
  bus_->Publish(channels_.state, &msg);
  last_state_seq_ = msg.seq;
  published_at_[static_cast<size_t>(msg.seq) % kLatencyRing] = {msg.seq, bus::MonotonicSeconds()};
  if (sensor_reader_) PublishSensors(msg.seq, awaiting_plan);
  return msg;
}

void SimServer::ReadSensors(bool stepped) {
  const double started = ThreadCpuSeconds();
  hbmpc_msgs::robot_sensors_t& msg = sensors_msg_;
  sensor_reader_->Read(sim_->data(), stepped, &msg);
  msg.model_fingerprint = sim_->fingerprint();
  msg.episode_id = sim_->episode_id();
  msg.physics_step = sim_->physics_step();
  sensor_noise_->Corrupt(stepped, &msg);
  sensors_pending_ = true;
  sensors_resendable_ = false;
  summary_.sensors_seconds += ThreadCpuSeconds() - started;
}

void SimServer::PublishSensors(int64_t state_seq, bool awaiting_plan) {
  const double started = ThreadCpuSeconds();
  hbmpc_msgs::robot_sensors_t& msg = sensors_msg_;
  msg.state_seq = state_seq;
  msg.awaiting_plan = awaiting_plan;
  sensors_pending_ = false;
  // One draw per message offered, resends excepted: a lockstep run drops the same messages. The
  // reading that goes with a state awaiting its plan is drawn but never dropped: the lockstep sim
  // waits for the plan that answers that state, and an estimator can only answer what it
  // received (such a drop deadlocked lockstep runs on the estimate). Realtime states await none.
  if (sensor_noise_->Drop() && !awaiting_plan) {
    sensors_resendable_ = false;
    ++summary_.sensors_dropped;
    bus_->counters().Increment("sensors_dropped");
  } else {
    msg.publish_wall_utime = bus::WallMicros();
    bus_->Publish(channels_.sensors, &msg);
    sensors_resendable_ = true;
    ++summary_.sensors_published;
    bus_->counters().Increment("sensors_published");
  }
  summary_.sensors_seconds += ThreadCpuSeconds() - started;
}

void SimServer::FlushSensors() {
  if (!sensor_reader_ || !sensors_pending_) return;
  // A lockstep boundary's state goes out awaiting its plan at the top of the next iteration, and
  // its reading with it (the estimator forwards awaiting_plan).
  if (config_.clock == Clock::kLockstep && running_ && !sim_->diverged() &&
      sim_->physics_step() % config_.plan_every == 0 && !bus::StopRequested() && !Finished()) {
    return;
  }
  PublishSensors(-1, false);
}

void SimServer::AnnounceDisturbances() {
  for (const disturbances::Disturbance& d : sim_->started_disturbances()) {
    hbmpc_msgs::disturbance_t msg = disturbances::ToMessage(d, 0, sim_->episode_id());
    bus_->Publish(channels_.disturbance, &msg);  // sets seq
    bus_->counters().Increment("disturbances_applied");
    ++summary_.disturbances_applied_count;
    if (summary_.disturbances_applied.size() < ServerSummary::kMaxListedDisturbances) {
      summary_.disturbances_applied.push_back({sim_->episode_id(), d});
    }
    spdlog::info("disturbance: episode {}, step {} ({:.3f} s): {} {} #{} on {}, impulse {:.3f} N s",
                 sim_->episode_id(), d.start_step, d.start_time,
                 d.kind == disturbances::Kind::kPush ? "push" : "kick", d.source, d.source_index,
                 d.body, d.impulse);
  }
}

void SimServer::StepOnce() {
  if (!sim_->Step()) return;
  if (sensor_reader_) ReadSensors(true);
  AnnounceDisturbances();
  ++summary_.physics_steps;
  if (sim_->control_source() == ControlSource::kPlan) {
    ++summary_.plan_steps;
    const double age = sim_->applied_plan_age();
    summary_.plan_age_sum_s += age;
    summary_.plan_age_max_s = std::max(summary_.plan_age_max_s, age);
    if (age > config_.stale_plan_age_s + 1e-9) ++summary_.stale_plan_steps;
    if (sim_->past_feedback()) ++summary_.past_feedback_steps;
    if (sim_->applied_plan_seq() != last_applied_plan_) {
      last_applied_plan_ = sim_->applied_plan_seq();
      const auto& [seq, at] =
          published_at_[static_cast<size_t>(sim_->plan_answers_state_seq()) % kLatencyRing];
      if (seq == sim_->plan_answers_state_seq()) {
        summary_.plan_latencies_ms.Add(1e3 * (bus::MonotonicSeconds() - at));
      }
    }
  } else {
    ++summary_.fallback_steps;
    bus_->counters().Increment("fallback_steps");
  }
  bus_->counters().Increment("physics_steps");
  if (sim_->diverged()) {
    spdlog::error("simulation diverged: {}", sim_->divergence_reason());
    bus_->counters().Increment("diverged");
    PublishState(false);
  }
}

void SimServer::Beat() {
  using hbmpc_msgs::heartbeat_t;
  if (sim_->diverged()) return heartbeat_.Tick(heartbeat_t::FAILED, sim_->divergence_reason());
  if (!running_) return heartbeat_.Tick(heartbeat_t::READY, "waiting for START");
  switch (sim_->control_source()) {
    case ControlSource::kHoldNoPlan:
      return heartbeat_.Tick(heartbeat_t::DEGRADED, "holding the last posture: no plan yet");
    case ControlSource::kHoldPlanExpired:
      return heartbeat_.Tick(heartbeat_t::DEGRADED, "holding the last posture: the plan ran out");
    default:
      return heartbeat_.Tick(heartbeat_t::RUNNING,
                             std::string("clock ") + ClockName(config_.clock));
  }
}

bool SimServer::Finished() const {
  // A bounded run (benchmarks, scripts) has nothing left to simulate once it diverged; an
  // open-ended one waits for a RESET from whoever owns the episode.
  return config_.max_sim_seconds > 0 &&
         (sim_->diverged() || sim_->time() >= config_.max_sim_seconds - 1e-9);
}

void SimServer::AdoptDelayedPlans() {
  while (!delayed_plans_.empty() && delayed_plans_.front().first <= sim_->physics_step()) {
    // Validated on arrival; what can fail now is the order (a repeat of the plan applied).
    const PlanDecision decision = sim_->AdoptPlan(&delayed_plans_.front().second);
    if (!decision.accepted) bus_->counters().Increment("delayed_plan_rejected_" + decision.reason);
    delayed_plans_.pop_front();
  }
}

void SimServer::RunLockstep() {
  double wait_started = 0;
  double announced = 0;
  while (!bus::StopRequested() && !Finished()) {
    if (!running_ || sim_->diverged()) {
      bus_->HandleFor(0.05);
      Beat();
      continue;
    }
    if (sim_->physics_step() % config_.plan_every == 0) {
      if (awaited_state_seq_ < 0) {
        PublishState(true);
        awaited_state_seq_ = last_state_seq_;
        boundary_answered_ = false;
        boundary_acknowledged_ = false;
        wait_started = announced = bus::MonotonicSeconds();
      }
      if (!BoundaryReleased()) {
        bus_->HandleFor(0.05);
        Beat();
        const double now = bus::MonotonicSeconds();
        // A planner that started (or restarted) after the state went out still gets to answer it.
        if (now - announced >= config_.heartbeat_period_s) {
          bus_->Resend(channels_.state, last_state_);
          bus_->counters().Increment("state_resent");
          if (sensors_resendable_ && sensors_msg_.state_seq == last_state_.seq) {
            bus_->Resend(channels_.sensors, sensors_msg_);
            bus_->counters().Increment("sensors_resent");
          }
          announced = now;
        }
        const double waited = now - wait_started;
        if (config_.plan_timeout_s > 0 && waited > config_.plan_timeout_s) {
          bus_->counters().Increment("lockstep_plan_timeouts");
          log_.Warn("plan_timeout", "state " + std::to_string(awaited_state_seq_) +
                                        " was not answered within the plan timeout; stepping on");
          boundary_answered_ = boundary_acknowledged_ = true;
        }
        if (!BoundaryReleased() || !running_) continue;
      }
      summary_.lockstep_wait_seconds += bus::MonotonicSeconds() - wait_started;
    } else {
      bus_->HandlePending();
      if (!running_) continue;
    }
    AdoptDelayedPlans();
    StepOnce();
    awaited_state_seq_ = -1;
    const int64_t step = sim_->physics_step();
    if (step % config_.plan_every != 0 && step % config_.publish_every == 0) PublishState(false);
    FlushSensors();
    Beat();
  }
}

void SimServer::RunPaced(bool realtime) {
  const double dt = sim_->model()->opt.timestep / config_.realtime_rate;
  double anchor_wall = 0;
  int64_t anchor_step = 0;
  bool anchored = false;
  while (!bus::StopRequested() && !Finished()) {
    if (!running_ || sim_->diverged()) {
      anchored = false;
      bus_->HandleFor(0.05);
      Beat();
      continue;
    }
    if (!anchored) {
      anchor_wall = bus::MonotonicSeconds();
      anchor_step = sim_->physics_step();
      anchored = true;
    }
    if (realtime) {
      const double due =
          anchor_wall + static_cast<double>(sim_->physics_step() - anchor_step + 1) * dt;
      const double wait = due - bus::MonotonicSeconds();
      if (wait > 0) {
        bus_->HandleFor(wait);
        continue;  // re-check: a message may have arrived before the step was due
      }
    }
    bus_->HandlePending();
    if (!running_) continue;
    StepOnce();
    if (sim_->physics_step() % config_.publish_every == 0) PublishState(false);
    FlushSensors();
    Beat();
  }
}

int SimServer::Run() {
  if (config_.autostart) {
    DoReset(*config_.autostart);
    running_ = true;
    run_started_s_ = bus::MonotonicSeconds();
  }
  PublishState(false);
  Beat();
  if (config_.clock == Clock::kLockstep) {
    RunLockstep();
  } else {
    RunPaced(config_.clock == Clock::kRealtime);
  }
  if (running_) summary_.wall_seconds += bus::MonotonicSeconds() - run_started_s_;
  running_ = false;
  FlushSensors();  // the last step's reading, if no state took it
  heartbeat_.Publish(hbmpc_msgs::heartbeat_t::STOPPING, "exiting");
  // A bounded run that diverged did not do what it was asked; an open-ended one reports the
  // divergence in its states and heartbeats and is stopped by whoever owns the episode.
  return config_.max_sim_seconds > 0 && sim_->diverged() ? 1 : 0;
}

ServerSummary SimServer::Summary() const {
  ServerSummary s = summary_;
  s.sim_seconds = sim_->time();
  if (s.wall_seconds > 0) {
    s.realtime_factor = s.sim_seconds / s.wall_seconds;
    s.steps_per_second = static_cast<double>(s.physics_steps) / s.wall_seconds;
  }
  s.diverged = sim_->diverged();
  s.divergence_reason = sim_->divergence_reason();
  s.has_plant = sim_->has_plant();
  s.plant = sim_->plant();
  s.plant_randomization = sim_->plant_randomization();
  s.plant_drawn = plant_drawn_;
  s.plant_episode_id = plant_episode_id_;
  s.plant_seed = plant_seed_;
  s.has_disturbances = sim_->has_disturbances();
  s.disturbance_spec = sim_->disturbance_spec();
  s.has_sensors = config_.publish_sensors;
  s.sensor_noise = config_.sensor_noise;
  return s;
}

}  // namespace hbmpc::sim_server
