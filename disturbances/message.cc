#include "disturbances/message.h"

#include <cmath>

namespace hbmpc::disturbances {

hbmpc_msgs::disturbance_t ToMessage(const Disturbance& d, int64_t seq, int64_t episode_id) {
  hbmpc_msgs::disturbance_t m{};
  m.utime = std::llround(d.start_time * 1e6);
  m.seq = seq;
  m.episode_id = episode_id;
  m.physics_step = d.start_step;
  // int8_t{} copies: lcm-gen declares the constants without a definition to bind a reference to.
  m.kind = d.kind == Kind::kPush ? int8_t{hbmpc_msgs::disturbance_t::PUSH}
                                 : int8_t{hbmpc_msgs::disturbance_t::KICK};
  m.source = d.source;
  m.source_index = d.source_index;
  m.body = d.body;
  m.start_time = d.start_time;
  m.duration = d.duration;
  for (int k = 0; k < 3; ++k) {
    m.force[k] = d.force[k];
    m.delta_v[k] = d.delta_v[k];
  }
  m.impulse = d.impulse;
  return m;
}

std::string CheckMessage(const hbmpc_msgs::disturbance_t& m) {
  if (m.kind != hbmpc_msgs::disturbance_t::PUSH && m.kind != hbmpc_msgs::disturbance_t::KICK) {
    return "kind " + std::to_string(m.kind) + " is neither PUSH (1) nor KICK (2)";
  }
  if (m.utime < 0 || m.physics_step < 0) return "negative utime or physics_step";
  if (m.body.empty()) return "no body";
  if (m.source.empty() || m.source_index < 0) return "no source or a negative source_index";
  for (int k = 0; k < 3; ++k) {
    if (!std::isfinite(m.force[k])) return "force[" + std::to_string(k) + "] is not finite";
    if (!std::isfinite(m.delta_v[k])) return "delta_v[" + std::to_string(k) + "] is not finite";
  }
  if (!std::isfinite(m.start_time) || m.start_time < 0) return "start_time is not a time";
  if (!std::isfinite(m.impulse) || m.impulse < 0) return "impulse is negative or not finite";
  if (m.kind == hbmpc_msgs::disturbance_t::PUSH) {
    if (!std::isfinite(m.duration) || m.duration <= 0) return "a push's duration must be > 0";
    if (m.delta_v[0] != 0 || m.delta_v[1] != 0 || m.delta_v[2] != 0) return "a push with delta_v";
  } else {
    if (m.duration != 0) return "a kick's duration must be 0";
    if (m.force[0] != 0 || m.force[1] != 0 || m.force[2] != 0) return "a kick with a force";
  }
  return "";
}

}  // namespace hbmpc::disturbances
