#pragma once
// Waiting on a bus in scenario tests.

#include <functional>
#include <string>

#include "bus/bus.h"
#include "bus/clock.h"

namespace hbmpc::testing {

// Handles messages until done() holds or timeout_s passes; returns done().
inline bool HandleUntil(bus::Bus& bus, const std::function<bool()>& done, double timeout_s) {
  const double deadline = bus::MonotonicSeconds() + timeout_s;
  while (!done()) {
    const double left = deadline - bus::MonotonicSeconds();
    if (left <= 0) return false;
    bus.HandleFor(std::min(left, 0.02));
  }
  return true;
}

// A bus of its own for each test case (scenario tests already run in a private namespace).
inline std::string TestBusUrl(int port) {
  return "udpm://239.255.76.67:" + std::to_string(port) + "?ttl=0";
}

}  // namespace hbmpc::testing
