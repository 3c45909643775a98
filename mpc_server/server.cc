#include "mpc_server/server.h"

#include <spdlog/spdlog.h>

#include <chrono>
#include <cmath>
#include <stdexcept>
#include <utility>

#include "bus/clock.h"
#include "bus/stop_signal.h"
#include "hbmpc_msgs/heartbeat_t.hpp"
#include "hbmpc_msgs/plan_t.hpp"
#include "hbmpc_msgs/planner_status_t.hpp"
#include "model/fingerprint.h"
#include "mpc_server/state_message.h"
#include "plan/plan_message.h"
#include "state/accept_state.h"

namespace hbmpc::mpc_server {
namespace {

using hbmpc_msgs::episode_command_t;

}  // namespace

MpcServer::MpcServer(MpcServerConfig config, bus::Channels channels, bus::Bus* bus,
                     const mjModel* model, Planner* planner, ThreadPool* pool,
                     CostFactory make_cost)
    : config_(std::move(config)),
      channels_(std::move(channels)),
      bus_(bus),
      model_(model),
      fingerprint_(model::InterfaceFingerprint(model)),
      planner_(planner),
      pool_(pool),
      make_cost_(std::move(make_cost)),
      heartbeat_(bus, channels_.heartbeat, "mpc_server", config_.heartbeat_period_s, fingerprint_),
      schedule_(ScheduleConfig{
          .mode = config_.mode,
          .iterations = config_.iterations,
          .split_iteration = config_.split_iteration,
          .fresh_state = config_.fresh_state,
          .measure_delay = config_.mode == Mode::kRealtime && config_.compensate_latency,
      }) {
  if (config_.plan_delay_steps < 0) throw std::invalid_argument("plan_delay_steps must be >= 0");
  if (config_.plan_budget_ms > 0) {
    if (config_.mode != Mode::kRealtime) {
      throw std::invalid_argument(
          "--plan-budget-ms degrades realtime plans: it needs --mode realtime");
    }
    degradation_.emplace(DegradationSettings{.budget_ms = config_.plan_budget_ms});
  }
  if (config_.compensate_latency) {
    if (config_.mode == Mode::kRealtime) {
      compensator_.emplace(model);
    } else if (config_.plan_delay_steps > 0) {
      compensator_.emplace(
          model, LatencyCompensatorSettings{.fixed_delay_steps = config_.plan_delay_steps});
    }
  }
  UseCost(config_.task, config_.cost);
  bus_->Subscribe<hbmpc_msgs::robot_state_t>(
      channels_.state, "state", [this](const auto& msg) { OnState(msg); }, 1000,
      bus::Bus::Publishers::kOne);
  bus_->Subscribe<episode_command_t>(channels_.episode_command, "command",
                                     [this](const auto& msg) { OnCommand(msg); });
}

void MpcServer::UseCost(const std::string& task, const std::string& variant) {
  if (cost_ && task == task_ && variant == variant_) return;
  cost_ = make_cost_(task, variant);
  task_ = task;
  variant_ = variant;
  planner_->SetCost(cost_.get());
  planner_->Reset();
  spdlog::info("planning {} with the {} cost", task_, variant_);
}

void MpcServer::OnState(const hbmpc_msgs::robot_state_t& msg) {
  if (!state::AcceptState(msg, model_, fingerprint_, &bus_->counters(), &log_)) return;
  if (msg.episode_id != episode_id_) {
    // A planner started (or restarted) mid-episode picks the episode up from the state stream.
    episode_id_ = msg.episode_id;
    planner_->Reset();
    if (compensator_) compensator_->Reset();
    bus_->counters().Increment("episode_joined");
    schedule_.ForgetNewest();
  }
  switch (schedule_.Offer({.seq = msg.seq,
                           .time = msg.time,
                           .awaiting_plan = msg.awaiting_plan != 0,
                           .trusted = msg.trusted != 0})) {
    case Offered::kTakenSuperseding:
      bus_->counters().Increment("state_superseded");  // the sim moved on without this answer
      [[fallthrough]];
    case Offered::kTaken:
      pending_ = msg;
      return;
    case Offered::kNotAwaited:
      return;
    case Offered::kUntrusted:
      // An estimator initialising or lost: planning from it would steer the robot by a state
      // that is not true. No plan goes out, so the sim's fallback holds.
      bus_->counters().Increment("state_untrusted");
      ++states_untrusted_;
      log_.Warn("state_untrusted", "holding: state " + std::to_string(msg.seq) +
                                       " is not trusted, no plan is published until one is");
      return;
    // Counted apart, so that a fault on the state path can be told from a loss.
    case Offered::kDuplicate:
      bus_->counters().Increment("state_duplicate");
      return;
    case Offered::kStale:
      bus_->counters().Increment("state_stale");
      return;
  }
}

void MpcServer::OnCommand(const episode_command_t& msg) {
  auto reject = [&](const std::string& reason, const std::string& detail) {
    bus_->counters().Increment("command_rejected_" + reason);
    log_.Warn("command_" + reason, "rejected an episode command: " + detail);
  };
  const bool reset = msg.command == episode_command_t::RESET;
  if (!reset && msg.command != episode_command_t::SET_TARGET &&
      msg.command != episode_command_t::START && msg.command != episode_command_t::STOP) {
    return reject("unknown_command", "command " + std::to_string(msg.command) + " is unknown");
  }
  if (msg.command == episode_command_t::START || msg.command == episode_command_t::STOP) return;
  // Every number is checked before anything is applied: a command the sim refuses, or a hostile
  // one, must neither reset the planner nor leave some of its parameters applied.
  if (reset && !(msg.reset_noise >= 0 && msg.reset_noise <= 1)) {  // NaN fails both
    return reject("bad_value", "reset_noise " + std::to_string(msg.reset_noise) +
                                   " is not in [0, 1]: the sim refuses this RESET");
  }
  const std::string& task = msg.task.empty() ? task_ : msg.task;
  if (task == "walk" && !(msg.walk_speed <= 0) &&
      (!std::isfinite(msg.walk_speed) || !std::isfinite(msg.walk_direction) ||
       !std::isfinite(msg.goal_time))) {
    return reject("bad_value", "walk_speed, walk_direction and goal_time must be finite");
  }
  for (int i = 0; i < msg.num_params; ++i) {
    if (!std::isfinite(msg.param_values[i])) {
      return reject("bad_value", "cost parameter '" + msg.param_names[i] + "' must be finite");
    }
  }
  // A SET_TARGET moves the goals of one episode. Before this planner has seen any episode it is
  // a re-announcement to a planner just started, and taken.
  if (msg.command == episode_command_t::SET_TARGET && episode_id_ >= 0 &&
      msg.episode_id != episode_id_) {
    return reject("other_episode", "SET_TARGET for episode " + std::to_string(msg.episode_id) +
                                       " while planning episode " + std::to_string(episode_id_));
  }
  const std::string& variant = msg.cost.empty() ? variant_ : msg.cost;
  try {
    // Names and values are checked on a scratch cost of the task and variant the command asks
    // for, so that an unknown name after a valid one leaves neither applied.
    if (msg.num_params > 0) {
      const std::unique_ptr<costs::Cost> scratch = make_cost_(task, variant);
      for (int i = 0; i < msg.num_params; ++i) {
        scratch->SetParameter(msg.param_names[i], msg.param_values[i]);
      }
    }
  } catch (const std::exception& e) {
    return reject("bad_value", e.what());
  }
  try {
    // SET_TARGET names the episode's task and cost too: a planner started mid-episode with other
    // flags takes them from the task manager's re-announcement (UseCost keeps a cost it has).
    if (reset || msg.command == episode_command_t::SET_TARGET) UseCost(task, variant);
    if (reset) {
      episode_id_ = msg.episode_id;
      schedule_.Reset();
      planner_->Reset();
      if (compensator_) compensator_->Reset();
    }
    // The cost takes the goals its task has (a Walk goal, in force from goal_time); the Push
    // target is not taken from commands but from each state planned (Cost::BeginPlanning).
    cost_->AnnounceGoals({.reset = reset,
                          .walk_speed = msg.walk_speed,
                          .walk_direction = msg.walk_direction,
                          .goal_time = msg.goal_time});
    // Named parameters last, so that an explicit "goal.speed" overrides the episode's walk speed.
    for (int i = 0; i < msg.num_params; ++i) {
      cost_->SetParameter(msg.param_names[i], msg.param_values[i]);
      bus_->counters().Increment("cost_parameters_set");
    }
    if (msg.num_params > 0) {
      spdlog::info("{} cost parameters from the episode command ({})", msg.num_params,
                   reset ? "reset" : "re-announced");
    }
    bus_->counters().Increment("command_accepted");
  } catch (const std::exception& e) {
    reject("bad_value", e.what());
  }
}

void MpcServer::Handle(double seconds) { bus_->HandleFor(seconds); }

bool MpcServer::StopRequested() { return bus::StopRequested(); }

double MpcServer::NowS() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

void MpcServer::TakePending() { std::swap(planning_, pending_); }  // both keep their arrays

void MpcServer::RepeatPlanned() { pending_ = planning_; }

int MpcServer::LoadState(const hbmpc_msgs::robot_state_t& state) {
  FromStateMessage(state, &planner_state_);
  // The received state's time and markers, before any prediction moves the time on.
  cost_->BeginPlanning(
      {.time = state.time, .nmocap = state.nmocap, .mocap_pos = planner_state_.mocap_pos.data()});
  return compensator_ ? compensator_->Predict(&planner_state_) : 0;
}

void MpcServer::LoadPlanned(bool mid_iteration) {
  predicted_steps_ = LoadState(planning_);
  if (mid_iteration) {
    planner_->SetFreshState(planner_state_);
  } else {
    planner_->SetState(planner_state_);
    iteration_sum_ = IterationStats{};
    if (degradation_) degradation_->PlanStarted(NowS());
  }
}

void MpcServer::AddIterationStats() {
  const IterationStats& s = planner_->stats();
  iteration_sum_.total_ms += s.total_ms;
  iteration_sum_.derivatives_ms += s.derivatives_ms;
  iteration_sum_.backward_pass_ms += s.backward_pass_ms;
  iteration_sum_.rollouts_ms += s.rollouts_ms;
  iteration_sum_.diverged_rollouts += s.diverged_rollouts;
  ++iterations_run_;
  derivative_knots_run_ += s.derivative_knots;
}

void MpcServer::Iterate() {
  planner_->Iterate(pool_);
  AddIterationStats();
}

void MpcServer::PrepareIteration() { planner_->PrepareIteration(pool_); }

void MpcServer::FinishIteration() {
  planner_->FinishIteration(pool_);
  AddIterationStats();
}

void MpcServer::Publish(int iterations) {
  const IterationStats& sum = iteration_sum_;
  const int predicted_steps = predicted_steps_;
  const hbmpc_msgs::robot_state_t& state = planning_;
  planner_->GetPlan(&plan_);
  if (plan_.NumKnots() == 0) {
    bus_->counters().Increment("plan_empty");
    return;
  }
  hbmpc_msgs::plan_t& msg = plan_msg_;
  plan::ToMessage(plan_, &msg);
  msg.utime = state.utime;
  msg.answers_state_seq = state.seq;
  msg.model_fingerprint = fingerprint_;
  msg.episode_id = state.episode_id;
  msg.planner = planner_->name();
  bus_->Publish(channels_.plan, &msg);
  if (compensator_) compensator_->SetAppliedPlan(plan_, state.time);

  const IterationStats& last = planner_->stats();
  hbmpc_msgs::planner_status_t& status = status_msg_;
  status.utime = state.utime;
  status.answers_state_seq = state.seq;
  status.plan_seq = msg.seq;
  status.planner = planner_->name();
  status.threads = pool_->num_threads();
  status.iterations = iterations;
  status.iteration_ms = sum.total_ms / iterations;
  status.derivatives_ms = sum.derivatives_ms / iterations;
  status.backward_pass_ms = sum.backward_pass_ms / iterations;
  status.rollouts_ms = sum.rollouts_ms / iterations;
  status.total_return = last.total_return;
  status.regularization = last.regularization;
  status.step_size = last.step_size;
  status.diverged_rollouts = sum.diverged_rollouts;
  status.state_prediction_ms = 1e3 * predicted_steps * model_->opt.timestep;
  status.states_untrusted = states_untrusted_;
  cost_->GoalValues(&status.goal_names, &status.goal_values);
  status.num_goals = static_cast<int32_t>(status.goal_names.size());
  bus_->Publish(channels_.planner_status, &status);
  bus_->counters().Increment("plans_published");
  if (degradation_) {
    if (degradation_->level() > 0) bus_->counters().Increment("plans_degraded");
    // What the effort scales: the rollouts (sampling's candidates, iLQG's line search, and, an
    // overestimate, iLQG's nominal rollout).
    if (degradation_->PlanPublished(NowS(), sum.rollouts_ms)) {
      planner_->SetEffort(degradation_->effort());
      bus_->counters().Increment("degradation_changes");
      log_.Warn("degradation", fmt::format("a plan took {:.1f} ms against a budget of {:.1f}: "
                                           "planning at effort {:.2f} from the next",
                                           degradation_->last_plan_ms(), config_.plan_budget_ms,
                                           degradation_->effort()));
    }
  }
}

void MpcServer::Withhold() { bus_->counters().Increment("plans_withheld_untrusted"); }

void MpcServer::ObserveDelay(double planned_time, double newest_time) {
  if (compensator_) compensator_->ObserveDelay(planned_time, newest_time);
}

void MpcServer::FreshStateTimedOut() { bus_->counters().Increment("fresh_state_timeout"); }

void MpcServer::Beat() {
  if (schedule_.holding()) {
    heartbeat_.Tick(hbmpc_msgs::heartbeat_t::DEGRADED,
                    "holding: the newest state is not trusted, no plan is published");
    return;
  }
  heartbeat_.Tick(
      episode_id_ < 0 ? hbmpc_msgs::heartbeat_t::READY : hbmpc_msgs::heartbeat_t::RUNNING,
      planner_->name() + " on " + task_ + "/" + variant_);
}

int MpcServer::Run() {
  heartbeat_.Publish(hbmpc_msgs::heartbeat_t::READY, "waiting for states");
  schedule_.Run(this);
  heartbeat_.Publish(hbmpc_msgs::heartbeat_t::STOPPING, "exiting");
  if (iterations_run_ > 0) {
    spdlog::info("{} iterations, {:.2f} knots with finite-difference derivatives per iteration",
                 iterations_run_, static_cast<double>(derivative_knots_run_) / iterations_run_);
  }
  if (degradation_) {
    std::string levels;
    const auto& plans = degradation_->plans_per_level();
    for (size_t i = 0; i < plans.size(); ++i) {
      levels += fmt::format("{}{} at effort {:.2f}", i ? ", " : "", plans[i],
                            degradation_->settings().levels[i]);
    }
    spdlog::info("degradation (budget {:.1f} ms): plans {}; {} steps down, {} up",
                 config_.plan_budget_ms, levels, degradation_->steps_down(),
                 degradation_->steps_up());
  }
  return 0;
}

}  // namespace hbmpc::mpc_server
