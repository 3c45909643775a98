#include "bus/heartbeat.h"

#include <unistd.h>

#include "bus/clock.h"

namespace hbmpc::bus {

Heartbeat::Heartbeat(Bus* bus, std::string channel, std::string process, double period_s,
                     int64_t model_fingerprint)
    : bus_(bus),
      channel_(std::move(channel)),
      process_(std::move(process)),
      period_s_(period_s),
      model_fingerprint_(model_fingerprint) {}

void Heartbeat::Tick(int8_t state, const std::string& detail) {
  if (state != last_state_ || MonotonicSeconds() - last_s_ >= period_s_) Publish(state, detail);
}

void Heartbeat::Publish(int8_t state, const std::string& detail) {
  hbmpc_msgs::heartbeat_t msg{};
  msg.utime = WallMicros();
  msg.process = process_;
  msg.pid = static_cast<int32_t>(getpid());
  msg.period_s = period_s_;
  msg.state = state;
  msg.detail = detail;
  msg.model_fingerprint = model_fingerprint_;
  bus_->counters().Fill(&msg);
  bus_->Publish(channel_, &msg);
  last_s_ = MonotonicSeconds();
  last_state_ = state;
}

}  // namespace hbmpc::bus
