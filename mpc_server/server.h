#pragma once
// mpc_server's loop on the bus: states and episode commands in, plans and planner status out.
//   lockstep — exactly `iterations` planner iterations for every state that awaits a plan; the plan
//              answers that state;
//   realtime — iterate continuously on the freshest state, publishing after every iteration.
// The episode (task, cost variant, target, parameters) follows the episode commands; a RESET for a
// new episode forgets the warm start. A planner started mid-episode joins it from the state stream
// and gets the cost parameters (which only commands carry) from the task manager, which re-sends
// the episode definition as a SET_TARGET when it sees the planner's first heartbeat; until that
// arrives (one planner loop) it plans with the cost's defaults. The heartbeat counter
// cost_parameters_set counts the parameters applied. A state no newer than the newest one taken
// (seq) is dropped and counted: state_duplicate (the same seq again), state_stale (older); a
// command with a number the sim would refuse or that cannot be used is rejected whole.

#include <mujoco/mujoco.h>

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>

#include "bus/bus.h"
#include "bus/channels.h"
#include "bus/heartbeat.h"
#include "hbmpc_msgs/episode_command_t.hpp"
#include "hbmpc_msgs/plan_t.hpp"
#include "hbmpc_msgs/planner_status_t.hpp"
#include "hbmpc_msgs/robot_state_t.hpp"
#include "mpc_server/latency_compensator.h"
#include "mpc_server/planner.h"
#include "mpc_server/thread_pool.h"
#include "plan/plan.h"
#include "costs/cost.h"

namespace hbmpc::mpc_server {

enum class Mode { kLockstep, kRealtime };
// "lockstep" | "realtime"; throws std::invalid_argument naming the allowed values.
Mode ParseMode(const std::string& name);

// fresh_state's longest wait for the next state: ten 2 ms physics steps, so that a sim running at
// a quarter of real time (a state every 8 ms of wall time) still answers within it.
constexpr double kFreshStateWaitS = 0.02;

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
};

// Builds the cost for (task, cost variant) on the planner's model; throws std::invalid_argument
// naming what is allowed.
using CostFactory =
    std::function<std::unique_ptr<costs::Cost>(const std::string& task, const std::string& variant)>;

class MpcServer {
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
  // Moves the pending state into planning_; false when none is pending.
  bool TakePendingState();
  // The walk goal and push target in force at `state`, and the state as planner_state_ (rolled
  // forward by the latency compensator); returns the physics steps predicted.
  int LoadState(const hbmpc_msgs::robot_state_t& state);
  // Plans from planning_ (realtime with split_iteration: from a fresher state if one arrives
  // mid-iteration, which then becomes planning_) and publishes the plan answering planning_.
  void PlanAndPublish(int iterations);
  void ApplyWalkGoal();
  // fresh_state: handles the bus until another state has been taken into pending_, or the wait
  // is over (counted as fresh_state_timeout).
  void WaitForNextState();
  void Beat();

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

  std::unique_ptr<costs::Cost> cost_;
  std::string task_, variant_;
  int64_t episode_id_ = -1;
  // Lockstep: the newest state awaiting a plan; realtime: the newest state. Plain members with a
  // flag, not optionals, so that copying a state in reuses the arrays of the last one: nothing on
  // the path from a state to its published plan allocates once the first plan has gone out.
  bool has_pending_ = false;
  hbmpc_msgs::robot_state_t pending_{};
  hbmpc_msgs::robot_state_t planning_{};  // the state being answered
  plan::Plan plan_;
  hbmpc_msgs::plan_t plan_msg_{};
  hbmpc_msgs::planner_status_t status_msg_{};
  // Walk goals announced for states later than `time` (episode_command_t::goal_time).
  struct WalkGoal {
    double speed = 0, direction = 0, time = 0;
  };
  std::optional<WalkGoal> next_walk_goal_;
  int64_t newest_state_seq_ = -1;  // the newest state taken into pending_ this episode
  int64_t states_taken_ = 0;       // states taken into pending_, over all episodes
  PlannerState planner_state_;
  int64_t iterations_run_ = 0, derivative_knots_run_ = 0;  // for the exit log
  std::optional<LatencyCompensator> compensator_;  // with compensate_latency, realtime or delayed lockstep
};

}  // namespace hbmpc::mpc_server
