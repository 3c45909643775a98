#include "logger/replay.h"

#include <lcm/lcm-cpp.hpp>
#include <stdexcept>
#include <thread>

#include "bus/clock.h"

namespace hbmpc::logger {

ReplayResult Replay(const std::vector<RawEvent>& events, const ReplayOptions& options,
                    const std::function<bool()>& stop) {
  lcm::LCM lcm(options.lcm_url);
  if (!lcm.good()) throw std::runtime_error("cannot open the LCM bus " + options.lcm_url);
  ReplayResult result;
  const double started = bus::MonotonicSeconds();
  const int64_t first = events.empty() ? 0 : events.front().timestamp;
  for (const RawEvent& e : events) {
    if (stop()) break;
    if (options.speed > 0) {
      const double due = started + 1e-6 * static_cast<double>(e.timestamp - first) / options.speed;
      const double wait = due - bus::MonotonicSeconds();
      if (wait > 0) std::this_thread::sleep_for(std::chrono::duration<double>(wait));
    }
    if (lcm.publish(e.channel, e.data.data(), static_cast<unsigned int>(e.data.size())) == 0) {
      ++result.published;
    } else {
      ++result.publish_failed;
    }
  }
  result.wall_seconds = bus::MonotonicSeconds() - started;
  return result;
}

}  // namespace hbmpc::logger
