#pragma once
// Which project type an LCM event carries, and its wire-checked decoding. The type is known from
// the channel name (the same --<name>-channel flags every process takes); events on other
// channels are identified by their fingerprint (the first 8 bytes) when it is a project type's,
// and are otherwise unknown (LCM's self-test, another project's traffic) and only counted.

#include <cstdint>
#include <string>
#include <string_view>
#include <variant>

#include "bus/channels.h"
#include "hbmpc_msgs/disturbance_t.hpp"
#include "hbmpc_msgs/episode_command_t.hpp"
#include "hbmpc_msgs/episode_status_t.hpp"
#include "hbmpc_msgs/heartbeat_t.hpp"
#include "hbmpc_msgs/plan_t.hpp"
#include "hbmpc_msgs/planner_status_t.hpp"
#include "hbmpc_msgs/robot_sensors_t.hpp"
#include "hbmpc_msgs/robot_state_t.hpp"
#include "hbmpc_msgs/run_metadata_t.hpp"
#include "wire/wire_check.h"

namespace hbmpc::logger {

enum class MessageType {
  kUnknown,
  kRobotState,
  kPlan,
  kEpisodeCommand,
  kEpisodeStatus,
  kPlannerStatus,
  kHeartbeat,
  kRunMetadata,
  kDisturbance,
  kRobotSensors,
};
std::string_view MessageTypeName(MessageType type);

// The channel's type if it is one of `channels`, else the type whose fingerprint the data starts
// with, else kUnknown.
MessageType IdentifyType(const bus::Channels& channels, const std::string& channel,
                         const void* data, int len);

using AnyMessage =
    std::variant<std::monostate, hbmpc_msgs::robot_state_t, hbmpc_msgs::plan_t,
                 hbmpc_msgs::episode_command_t, hbmpc_msgs::episode_status_t,
                 hbmpc_msgs::planner_status_t, hbmpc_msgs::heartbeat_t, hbmpc_msgs::run_metadata_t,
                 hbmpc_msgs::disturbance_t, hbmpc_msgs::robot_sensors_t>;

// Decodes through wire::DecodeChecked; monostate (and the reason in *why) when the data is not
// a valid message of `type`.
AnyMessage DecodeAs(MessageType type, const void* data, int len, wire::WireCheck* why);

// Sequence numbers are per publisher and channel: heartbeats share one channel among all
// processes, so their stream key includes the process name.
struct SequenceKey {
  std::string stream;
  int64_t seq = -1;
};
SequenceKey SequenceOf(const std::string& channel, const AnyMessage& message);

}  // namespace hbmpc::logger
