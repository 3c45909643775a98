#pragma once
// mpc_server's loop on the bus: states and episode commands in, plans and planner status out.
// When it iterates, on which state and when it publishes is the schedule's (plan_schedule.h):
//   lockstep — exactly `iterations` planner iterations for every state that awaits a plan; the plan
//              answers that state;
//   realtime — iterate continuously on the freshest state, publishing after every iteration.
// The server is the schedule's host: it checks what arrives, keeps the states, runs the planner
// and publishes. The task's goals are the cost's (Cost::AnnounceGoals, Cost::BeginPlanning): the
// server hands it every accepted command's goals and every state it plans from.
// The episode (task, cost variant, target, parameters) follows the episode commands; a RESET for a
// new episode forgets the warm start. A planner started mid-episode joins it from the state stream
// and gets the cost parameters (which only commands carry) from the task manager, which re-sends
// the episode definition as a SET_TARGET when it sees the planner's first heartbeat; until that
// arrives (one planner loop) it plans with the cost's defaults. The heartbeat counter
// cost_parameters_set counts the parameters applied. A state no newer than the newest one taken
// (seq) is dropped and counted: state_duplicate (the same seq again), state_stale (older); a
// command with a number the sim would refuse or that cannot be used is rejected whole. A state
// that is not trusted (robot_state_t.trusted false) is planned from by nothing: the planner holds
// (plan_schedule.h), counts it (state_untrusted; plans_withheld_untrusted for a plan it was making
// when one arrived, planner_status_t.states_untrusted), and its heartbeat says DEGRADED.

#include <mujoco/mujoco.h>

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>

#include "bus/bus.h"
#include "bus/channels.h"
#include "bus/heartbeat.h"
#include "costs/cost.h"
#include "hbmpc_msgs/episode_command_t.hpp"
#include "hbmpc_msgs/plan_t.hpp"
#include "hbmpc_msgs/planner_status_t.hpp"
#include "hbmpc_msgs/robot_state_t.hpp"
#include "mpc_server/degradation.h"
#include "mpc_server/latency_compensator.h"
#include "mpc_server/plan_schedule.h"
#include "mpc_server/planner.h"
#include "mpc_server/thread_pool.h"
#include "plan/plan.h"

namespace hbmpc::mpc_server {

struct MpcServerConfig {
  Mode mode = Mode::kLockstep;
  int iterations = 1;  // lockstep: iterations per awaited state
  // Until an episode command names them.
  std::string task = "stand";
  std::string cost = "shaped";
  double heartbeat_period_s = 0.5;
  // Realtime: plan from the received state rolled forward by the measured planning delay (see
  // latency_compensator.h). In lockstep, by plan_delay_steps.
  bool compensate_latency = true;
  // Realtime: split each iteration (Planner::PrepareIteration / FinishIteration) and take the
  // newest state between the halves. Off by default: it halves Walk's plan latency but fell more
  // often (docs/research/realtime.md, W10). Ignored in lockstep.
  bool split_iteration = false;
  // Realtime: start each iteration on the first state that arrives after the last plan was
  // published, not on one that waited out that plan's iteration (0–1 physics steps old): the
  // latency drops by that age at the cost of the wait (≤ one state period, at most
  // kFreshStateWaitS; after that the planner goes on with what it has). Ignored in lockstep.
  bool fresh_state = false;
  // Lockstep: the sim holds each plan back this many physics steps (sim_server
  // --plan-delay-steps); with compensate_latency the planner then plans from the state rolled
  // forward by exactly that, as a realtime planner does by the delay it measures.
  int plan_delay_steps = 0;
  // Realtime: a plan's time budget (ms); plans slower than it make the planner do less
  // (degradation.h). 0: off, and in lockstep (refused there).
  double plan_budget_ms = 0;
};

// Builds the cost for (task, cost variant) on the planner's model; throws std::invalid_argument
// naming what is allowed.
using CostFactory = std::function<std::unique_ptr<costs::Cost>(const std::string& task,
                                                               const std::string& variant)>;

class MpcServer : private PlanSchedule::Host {
 public:
  // `model` is the scene as the sim loads it (for validating states); the planner plans on its own
  // copy. Both must outlive the server.
  MpcServer(MpcServerConfig config, bus::Channels channels, bus::Bus* bus, const mjModel* model,
            Planner* planner, ThreadPool* pool, CostFactory make_cost);

  // Runs until SIGINT/SIGTERM. Returns the process exit code.
  int Run();

 private:
  void OnState(const hbmpc_msgs::robot_state_t& msg);
  void OnCommand(const hbmpc_msgs::episode_command_t& msg);
  void UseCost(const std::string& task, const std::string& variant);
  // The state as planner_state_, rolled forward by the latency compensator, after the cost took
  // its goals from it; returns the physics steps predicted.
  int LoadState(const hbmpc_msgs::robot_state_t& state);

  // PlanSchedule::Host.
  void Handle(double seconds) override;
  bool StopRequested() override;
  double NowS() override;
  void TakePending() override;
  void RepeatPlanned() override;
  void LoadPlanned(bool mid_iteration) override;
  void Iterate() override;
  void PrepareIteration() override;
  void FinishIteration() override;
  void Publish(int iterations) override;
  void Withhold() override;
  void ObserveDelay(double planned_time, double newest_time) override;
  void FreshStateTimedOut() override;
  void Beat() override;
  void AddIterationStats();

  MpcServerConfig config_;
  bus::Channels channels_;
  bus::Bus* bus_;
  const mjModel* model_;
  int64_t fingerprint_;
  Planner* planner_;
  ThreadPool* pool_;
  CostFactory make_cost_;
  bus::Heartbeat heartbeat_;
  bus::RateLimitedLog log_;
  PlanSchedule schedule_;

  std::unique_ptr<costs::Cost> cost_;
  std::string task_, variant_;
  int64_t episode_id_ = -1;
  // The schedule's two slots. Lockstep: the newest state awaiting a plan; realtime: the newest
  // state. Plain members (the schedule knows whether one is pending), so that copying a state in
  // reuses the arrays of the last one: nothing on the path from a state to its published plan
  // allocates once the first plan has gone out.
  hbmpc_msgs::robot_state_t pending_{};
  hbmpc_msgs::robot_state_t planning_{};  // the state being answered
  plan::Plan plan_;
  hbmpc_msgs::plan_t plan_msg_{};
  hbmpc_msgs::planner_status_t status_msg_{};
  PlannerState planner_state_;
  int predicted_steps_ = 0;       // by the latency compensator, for the plan being made
  IterationStats iteration_sum_;  // over the iterations of the plan being made
  int64_t iterations_run_ = 0, derivative_knots_run_ = 0;  // for the exit log
  int64_t states_untrusted_ = 0;                           // for planner_status_t
  std::optional<LatencyCompensator>
      compensator_;  // with compensate_latency, realtime or delayed lockstep
  std::optional<DegradationPolicy> degradation_;  // with plan_budget_ms, realtime
};

}  // namespace hbmpc::mpc_server
