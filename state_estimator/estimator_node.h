#pragma once
// What the state_estimator process does with each sensor message, without the bus: check it,
// decide whether the filter starts over (first message, a new episode, a gap in physics_step
// longer than max_gap_steps), run the filter, and fill the robot_state_t the planner reads — with
// the sim's state seq and awaiting_plan, so that the lockstep handshake runs through it.

#include <mujoco/mujoco.h>

#include <cstdint>
#include <string>

#include "bus/counters.h"
#include "hbmpc_msgs/robot_sensors_t.hpp"
#include "hbmpc_msgs/robot_state_t.hpp"
#include "model/model.h"
#include "sensors/sensors.h"
#include "state_estimator/estimator.h"

namespace hbmpc::state_estimator {

struct NodeConfig {
  EstimatorConfig estimator;
  // A jump in physics_step larger than this (messages lost, the sim paused) starts the filter
  // over: 25 steps is 50 ms, beyond which integrating one IMU reading over the hole is a guess.
  int max_gap_steps = 25;
  // A start mid-episode (a restarted estimator, a gap) guesses the base's velocity and position:
  // its estimates are published untrusted (the planner holds, the sim's fallback acts) for this
  // many physics steps (0.25 s) while the filter converges. A start at an episode's physics step
  // 0 — the reset state, at rest — is trusted at once (in lockstep the sim waits on its plan).
  int warmup_steps = 125;
  // Where a new episode's pelvis x, y and yaw come from (no sensor gives them): this keyframe
  // (the model's qpos0 if it has none).
  std::string keyframe = "home";
};

class EstimatorNode {
 public:
  // counters: the process's (heartbeat) counters; the node adds "sensors_rejected_<reason>",
  // "sensors_repeated" (a step again: its estimate is sent again under the new state seq),
  // "estimator_reinitialised" and "estimator_reinitialised_<why>", "estimates_published".
  EstimatorNode(const mjModel* m, const NodeConfig& config, bus::Counters* counters);

  // The estimate to publish for msg, or nullptr: when msg is rejected, and when the sim published
  // no state for that physics step (state_seq < 0: the filter still runs, the planner sees the
  // cadence it would see from the sim). The state's seq is msg.state_seq: publish it unchanged
  // (the caller stamps publish_wall_utime). Valid until the next call.
  hbmpc_msgs::robot_state_t* Process(const hbmpc_msgs::robot_sensors_t& msg);

  int64_t fingerprint() const { return fingerprint_; }
  const Estimator& estimator() const { return estimator_; }
  bool initialized() const { return initialized_; }
  // Why the filter last started over ("start", "new_episode", "gap"), for logs.
  const std::string& last_reinit_reason() const { return last_reinit_; }
  // The last rejection: its counter name and what was wrong, for a rate-limited log.
  const std::string& last_rejection() const { return last_rejection_; }
  const std::string& last_rejection_detail() const { return last_rejection_detail_; }

 private:
  void Reinitialise(const std::string& why, const BaseGuess& guess, int64_t physics_step);
  void FillState(const hbmpc_msgs::robot_sensors_t& msg);

  const mjModel* m_;
  NodeConfig config_;
  bus::Counters* counters_;
  int64_t fingerprint_;
  Estimator estimator_;
  sensors::SensorLayout sensor_layout_;  // for the messages' check
  model::DataPtr d_;                     // the estimate, forwarded for sensordata
  BaseGuess keyframe_guess_;
  SensorReading reading_;
  hbmpc_msgs::robot_state_t state_;
  bool initialized_ = false;
  bool published_step_ = false;    // state_ holds the estimate of physics_step_
  int64_t trusted_from_step_ = 0;  // the first physics step whose estimate is trusted
  int64_t episode_id_ = 0, physics_step_ = 0;
  std::string last_reinit_, last_rejection_, last_rejection_detail_;
};

}  // namespace hbmpc::state_estimator
