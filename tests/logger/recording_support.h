#pragma once
// Helpers of the logger's scenario tests: a folder per case, processes run to the end, and a
// recorder started and known to be listening before anything it must see is published.

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "bus/bus.h"
#include "hbmpc_msgs/heartbeat_t.hpp"
#include "tests/support/bus_wait.h"
#include "tests/support/process.h"

namespace hbmpc::logger::recording {

namespace fs = std::filesystem;

inline fs::path TestDir(const std::string& name) {
  const fs::path dir =
      fs::temp_directory_path() / ("logger_scenario_" + std::to_string(getpid())) / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

inline int RunToEnd(std::vector<std::string> argv, const std::string& log, double timeout_s = 120) {
  hbmpc::testing::Process p(std::move(argv), log);
  const auto status = p.Wait(timeout_s);
  return status ? *status : -1;
}

inline std::string ReadText(const fs::path& p) {
  std::ifstream in(p);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// Waits (up to timeout_s) for the logger's first heartbeat on the bus at `url`: it is subscribed
// by then. A bus of its own, so that no handler outlives the wait.
inline bool WaitForLogger(const std::string& url, double timeout_s = 10) {
  bus::Bus bus(url);
  bool up = false;
  bus.Subscribe<hbmpc_msgs::heartbeat_t>(
      "HBMPC_HEARTBEAT", "logger_hb",
      [&](const hbmpc_msgs::heartbeat_t& h) { up |= h.process == "logger"; });
  return hbmpc::testing::HandleUntil(
      bus, [&] { return up; }, timeout_s);
}

}  // namespace hbmpc::logger::recording
