#include "logger/message_types.h"

namespace hbmpc::logger {
namespace {

int64_t LeadingFingerprint(const void* data, int len) {
  if (len < 8) return 0;
  const auto* p = static_cast<const uint8_t*>(data);
  uint64_t v = 0;
  for (int i = 0; i < 8; ++i) v = (v << 8) | p[i];
  return static_cast<int64_t>(v);
}

template <class T>
AnyMessage Decode(const void* data, int len, wire::WireCheck* why) {
  std::optional<T> m = wire::DecodeChecked<T>(data, len, why);
  if (!m) return std::monostate{};
  return std::move(*m);
}

}  // namespace

std::string_view MessageTypeName(MessageType type) {
  switch (type) {
    case MessageType::kRobotState:
      return "robot_state_t";
    case MessageType::kPlan:
      return "plan_t";
    case MessageType::kEpisodeCommand:
      return "episode_command_t";
    case MessageType::kEpisodeStatus:
      return "episode_status_t";
    case MessageType::kPlannerStatus:
      return "planner_status_t";
    case MessageType::kHeartbeat:
      return "heartbeat_t";
    case MessageType::kRunMetadata:
      return "run_metadata_t";
    case MessageType::kDisturbance:
      return "disturbance_t";
    case MessageType::kRobotSensors:
      return "robot_sensors_t";
    case MessageType::kUnknown:
      break;
  }
  return "unknown";
}

MessageType IdentifyType(const bus::Channels& c, const std::string& channel, const void* data,
                         int len) {
  if (channel == c.state) return MessageType::kRobotState;
  if (channel == c.plan) return MessageType::kPlan;
  if (channel == c.episode_command) return MessageType::kEpisodeCommand;
  if (channel == c.episode_status) return MessageType::kEpisodeStatus;
  if (channel == c.planner_status) return MessageType::kPlannerStatus;
  if (channel == c.heartbeat) return MessageType::kHeartbeat;
  if (channel == c.run_metadata) return MessageType::kRunMetadata;
  if (channel == c.disturbance) return MessageType::kDisturbance;
  if (channel == c.sensors) return MessageType::kRobotSensors;
  const int64_t hash = LeadingFingerprint(data, len);
  if (hash == 0) return MessageType::kUnknown;
  if (hash == hbmpc_msgs::robot_state_t::getHash()) return MessageType::kRobotState;
  if (hash == hbmpc_msgs::plan_t::getHash()) return MessageType::kPlan;
  if (hash == hbmpc_msgs::episode_command_t::getHash()) return MessageType::kEpisodeCommand;
  if (hash == hbmpc_msgs::episode_status_t::getHash()) return MessageType::kEpisodeStatus;
  if (hash == hbmpc_msgs::planner_status_t::getHash()) return MessageType::kPlannerStatus;
  if (hash == hbmpc_msgs::heartbeat_t::getHash()) return MessageType::kHeartbeat;
  if (hash == hbmpc_msgs::run_metadata_t::getHash()) return MessageType::kRunMetadata;
  if (hash == hbmpc_msgs::disturbance_t::getHash()) return MessageType::kDisturbance;
  if (hash == hbmpc_msgs::robot_sensors_t::getHash()) return MessageType::kRobotSensors;
  return MessageType::kUnknown;
}

AnyMessage DecodeAs(MessageType type, const void* data, int len, wire::WireCheck* why) {
  switch (type) {
    case MessageType::kRobotState:
      return Decode<hbmpc_msgs::robot_state_t>(data, len, why);
    case MessageType::kPlan:
      return Decode<hbmpc_msgs::plan_t>(data, len, why);
    case MessageType::kEpisodeCommand:
      return Decode<hbmpc_msgs::episode_command_t>(data, len, why);
    case MessageType::kEpisodeStatus:
      return Decode<hbmpc_msgs::episode_status_t>(data, len, why);
    case MessageType::kPlannerStatus:
      return Decode<hbmpc_msgs::planner_status_t>(data, len, why);
    case MessageType::kHeartbeat:
      return Decode<hbmpc_msgs::heartbeat_t>(data, len, why);
    case MessageType::kRunMetadata:
      return Decode<hbmpc_msgs::run_metadata_t>(data, len, why);
    case MessageType::kDisturbance:
      return Decode<hbmpc_msgs::disturbance_t>(data, len, why);
    case MessageType::kRobotSensors:
      return Decode<hbmpc_msgs::robot_sensors_t>(data, len, why);
    case MessageType::kUnknown:
      break;
  }
  if (why != nullptr) {
    *why = wire::WireCheck::Failure(wire::WireError::kFingerprintMismatch, "not a project type");
  }
  return std::monostate{};
}

SequenceKey SequenceOf(const std::string& channel, const AnyMessage& message) {
  return std::visit(
      [&](const auto& m) -> SequenceKey {
        using T = std::decay_t<decltype(m)>;
        if constexpr (std::is_same_v<T, std::monostate>) {
          return {channel, -1};
        } else if constexpr (std::is_same_v<T, hbmpc_msgs::heartbeat_t>) {
          return {channel + "/" + m.process, m.seq};
        } else {
          return {channel, m.seq};
        }
      },
      message);
}

}  // namespace hbmpc::logger
