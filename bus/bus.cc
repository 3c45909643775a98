#include "bus/bus.h"

#include <poll.h>

#include <stdexcept>

namespace hbmpc::bus {

std::string WithLargeReceiveBuffer(const std::string& url) {
  if (url.rfind("udpm://", 0) != 0 || url.find("recv_buf_size=") != std::string::npos) return url;
  return url + (url.find('?') == std::string::npos ? "?" : "&") + "recv_buf_size=8388608";
}

Bus::Bus(const std::string& url) : url_(url), lcm_(WithLargeReceiveBuffer(url)) {
  if (!lcm_.good()) {
    throw std::runtime_error(
        "cannot open the LCM bus '" + url +
        "': for udpm:// buses multicast must be routed (inside a private network namespace: "
        "scripts/private-bus COMMAND; on a host: ip route add 224.0.0.0/4 dev lo)");
  }
}

bool Bus::WaitReadable(double timeout_s) {
  pollfd fd{.fd = lcm_.getFileno(), .events = POLLIN, .revents = 0};
  // ppoll rather than poll: realtime pacing waits for fractions of a millisecond.
  timespec timeout{};
  if (timeout_s > 0) {
    timeout.tv_sec = static_cast<time_t>(timeout_s);
    timeout.tv_nsec = static_cast<long>((timeout_s - static_cast<double>(timeout.tv_sec)) * 1e9);
  }
  return ppoll(&fd, 1, &timeout, nullptr) > 0 && (fd.revents & POLLIN);
}

int Bus::HandleFor(double timeout_s) {
  int handled = 0;
  if (!WaitReadable(timeout_s)) return 0;
  do {
    if (lcm_.handle() != 0) {
      counters_.Increment("handle_failed");
      break;
    }
    ++handled;
  } while (WaitReadable(0.0));
  return handled;
}

}  // namespace hbmpc::bus
