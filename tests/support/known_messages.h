#pragma once
// One message of every hbmpc_msgs type with every array filled, for round trips, the wire check and
// the Java cross-check. tests/lcmtypes/JavaDecodeCheck.java builds the same values field by field;
// keep both in step (the Java test compares the encodings byte for byte).

#include <cstdint>
#include <vector>

#include "hbmpc_msgs/disturbance_t.hpp"
#include "hbmpc_msgs/episode_command_t.hpp"
#include "hbmpc_msgs/episode_status_t.hpp"
#include "hbmpc_msgs/heartbeat_t.hpp"
#include "hbmpc_msgs/plan_t.hpp"
#include "hbmpc_msgs/planner_status_t.hpp"
#include "hbmpc_msgs/robot_sensors_t.hpp"
#include "hbmpc_msgs/robot_state_t.hpp"
#include "hbmpc_msgs/run_metadata_t.hpp"

namespace hbmpc::wire::testing {

hbmpc_msgs::robot_state_t KnownRobotState();
hbmpc_msgs::plan_t KnownPlan();
hbmpc_msgs::episode_command_t KnownEpisodeCommand();
hbmpc_msgs::episode_status_t KnownEpisodeStatus();
hbmpc_msgs::planner_status_t KnownPlannerStatus();
hbmpc_msgs::heartbeat_t KnownHeartbeat();
hbmpc_msgs::run_metadata_t KnownRunMetadata();
hbmpc_msgs::disturbance_t KnownDisturbance();
hbmpc_msgs::robot_sensors_t KnownRobotSensors();

template <class T>
std::vector<uint8_t> Encode(const T& message) {
  std::vector<uint8_t> bytes(static_cast<size_t>(message.getEncodedSize()));
  const int written = message.encode(bytes.data(), 0, static_cast<int>(bytes.size()));
  bytes.resize(written < 0 ? 0 : static_cast<size_t>(written));
  return bytes;
}

}  // namespace hbmpc::wire::testing
