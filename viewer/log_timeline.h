#pragma once
// One episode of a log as a sequence of moments to draw: for any sim time, the last state at or
// before it, with the episode status, planner status and plan current at that state.

#include <string>
#include <vector>

#include "hbmpc_msgs/disturbance_t.hpp"
#include "hbmpc_msgs/episode_status_t.hpp"
#include "hbmpc_msgs/plan_t.hpp"
#include "hbmpc_msgs/planner_status_t.hpp"
#include "hbmpc_msgs/robot_state_t.hpp"
#include "logger/decoded_log.h"

namespace hbmpc::viewer {

struct Moment {
  const hbmpc_msgs::robot_state_t* state = nullptr;
  const hbmpc_msgs::episode_status_t* status = nullptr;          // null before the first
  const hbmpc_msgs::planner_status_t* planner_status = nullptr;  // null when none was logged
  const hbmpc_msgs::plan_t* plan = nullptr;  // the newest plan answering a state at or before it
  double realtime_factor = -1;               // over the last second of sim time; -1 unknown
};

class LogTimeline {
 public:
  // Takes the episode with the most states (a log normally holds one). Throws std::runtime_error
  // naming `source` when the log holds no states.
  LogTimeline(const logger::DecodedLog& log, const std::string& source);

  // The scene the log was recorded in: the scenario's `scene`, else its task's scene; "" when the
  // log names neither.
  const std::string& scene() const { return scene_; }
  int64_t episode_id() const { return episode_id_; }
  double start_time() const { return states_.front().time; }
  double end_time() const { return states_.back().time; }
  size_t num_states() const { return states_.size(); }

  // The episode's disturbances (those that pass disturbances::CheckMessage), in start order.
  const std::vector<hbmpc_msgs::disturbance_t>& disturbances() const { return disturbances_; }

  // Throws std::runtime_error when t lies outside [start_time(), end_time()].
  Moment At(double t) const;

 private:
  std::string source_;
  std::string scene_;
  int64_t episode_id_ = 0;
  std::vector<hbmpc_msgs::robot_state_t> states_;  // in sim time order
  std::vector<hbmpc_msgs::episode_status_t> statuses_;
  std::vector<hbmpc_msgs::planner_status_t> planner_statuses_;
  std::vector<hbmpc_msgs::plan_t> plans_;
  std::vector<hbmpc_msgs::disturbance_t> disturbances_;
};

}  // namespace hbmpc::viewer
