// Fault scenario 7 (issue 8): hostile input on every channel while a whole system runs — the sim
// (realtime, slowed), mpc_server (iLQG), the task manager and the logger. 10 000 messages of random
// bytes per channel, truncated encodings, declared array sizes far beyond the bytes sent, NaN and
// Inf, wrong model fingerprints: every process stays up and keeps its heartbeat, its memory stays
// bounded, and every undecodable message is counted exactly by every process that subscribes to
// its channel. Sending is paced so that no socket buffer overflows (the counts must be exact).

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstring>
#include <fstream>
#include <lcm/lcm-cpp.hpp>
#include <map>
#include <memory>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "bus/bus.h"
#include "bus/clock.h"
#include "hbmpc_msgs/episode_status_t.hpp"
#include "hbmpc_msgs/heartbeat_t.hpp"
#include "hbmpc_msgs/plan_t.hpp"
#include "hbmpc_msgs/robot_state_t.hpp"
#include "tests/reliability/run_dir.h"
#include "tests/scenario_support/bus_wait.h"
#include "tests/scenario_support/heartbeat_counter.h"
#include "tests/scenario_support/process.h"

namespace hbmpc {
namespace {

using hbmpc_msgs::heartbeat_t;
using hbmpc_msgs::robot_state_t;
using reliability::FreshDir;
using reliability::NothingLeftBehind;
using reliability::Slurp;
using scenario::BinPath;
using scenario::Counter;
using scenario::HandleUntil;
using scenario::Process;

// Resident memory of a process (MB), from /proc.
double RssMb(int pid) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/status");
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("VmRSS:", 0) == 0) return std::stod(line.substr(6)) / 1024.0;
  }
  return NAN;
}

template <class T>
std::vector<uint8_t> Encode(const T& m) {
  std::vector<uint8_t> bytes(static_cast<size_t>(m.getEncodedSize()));
  m.encode(bytes.data(), 0, static_cast<int>(bytes.size()));
  return bytes;
}

TEST(HostileInput, EveryProcessSurvivesCountsAndStaysBounded) {
  const std::string dir = FreshDir("hostile");
  const std::string url = scenario::TestBusUrl(7896);
  bus::Bus bus(url);
  std::map<std::string, heartbeat_t> beats;
  std::optional<robot_state_t> last_state;
  bus.Subscribe<heartbeat_t>(
      "HBMPC_HEARTBEAT", "heartbeat", [&](const heartbeat_t& h) { beats[h.process] = h; }, 100000);
  bus.Subscribe<robot_state_t>(
      "HBMPC_STATE", "state",
      [&](const robot_state_t& s) {
        if (s.episode_id == 1) last_state = s;
      },
      100000);

  Process logger({BinPath("logger"), "--lcm-url", url, "record", dir + "/run.lcmlog"},
                 dir + "/logger.log");
  Process sim({BinPath("sim_server"), "--lcm-url", url, "--clock", "realtime", "--realtime-rate",
               "0.25", "--publish-every", "10", "--heartbeat-period", "0.2"},
              dir + "/sim_server.log");
  Process planner({BinPath("mpc_server"), "--lcm-url", url, "--planner", "ilqg", "--mode",
                   "realtime", "--task", "stand", "--threads", "1", "--setting", "horizon=0.2"},
                  dir + "/mpc_server.log");
  Process manager({BinPath("task_manager"), "--lcm-url", url, "--task", "stand", "--protocol",
                   "extended", "--episode-seconds", "60", "--clock", "realtime", "--wait-for",
                   "sim_server,mpc_server", "--summary-json", dir + "/summary.json"},
                  dir + "/task_manager.log");
  ASSERT_TRUE(HandleUntil(bus, [&] { return last_state && last_state->time > 0.5; }, 60.0))
      << Slurp(dir + "/task_manager.log");
  const std::map<std::string, int> pids = {{"sim_server", sim.pid()},
                                           {"mpc_server", planner.pid()},
                                           {"task_manager", manager.pid()},
                                           {"logger", logger.pid()}};
  std::map<std::string, double> rss_before;
  for (const auto& [name, pid] : pids) rss_before[name] = RssMb(pid);

  // Paced: 10 messages, then whatever the test's own bus holds, then 25 ms — slow enough that a
  // planner busy with an iteration (LCM queues at most 100 commands for it meanwhile) drops none.
  lcm::LCM raw(url);
  int sent = 0;
  auto pace = [&] {
    if (++sent % 10 == 0) {
      bus.HandlePending();
      usleep(25000);
    }
  };
  std::mt19937 rng(7);
  // 10 000 messages of random bytes, spread over every channel in turn.
  constexpr int kRandom = 10000;
  const std::vector<std::string> channels = {"HBMPC_STATE", "HBMPC_PLAN", "HBMPC_EPISODE_COMMAND",
                                             "HBMPC_EPISODE_STATUS", "HBMPC_PLANNER_STATUS",
                                             "HBMPC_HEARTBEAT", "HBMPC_RUN_METADATA"};
  std::map<std::string, int> random_on;
  for (int i = 0; i < kRandom; ++i) {
    const std::string& channel = channels[i % channels.size()];
    std::vector<uint8_t> junk(1 + rng() % 1400);
    for (auto& b : junk) b = static_cast<uint8_t>(rng());
    raw.publish(channel, junk.data(), static_cast<unsigned>(junk.size()));
    ++random_on[channel];
    pace();
  }
  // A real state, then hostile variants of it: cut short, a declared qpos count of 2^31 − 1 with
  // the bytes of a normal one (the count field follows the fixed-size header fields; found by
  // re-encoding with a different count), NaN and Inf, a foreign model fingerprint.
  ASSERT_TRUE(last_state);
  const robot_state_t good = *last_state;
  const std::vector<uint8_t> good_bytes = Encode(good);
  constexpr int kEach = 100;
  int truncated = 0, huge = 0;
  for (int i = 0; i < kEach; ++i) {
    raw.publish("HBMPC_STATE", good_bytes.data(),
                static_cast<unsigned>(1 + rng() % (good_bytes.size() - 1)));
    ++truncated;
    pace();
  }
  robot_state_t shorter = good;
  shorter.nq = good.nq - 1;
  shorter.qpos.pop_back();
  const std::vector<uint8_t> shorter_bytes = Encode(shorter);
  // The first byte where the two encodings differ is in the nq field (4 bytes, big-endian).
  size_t at = 8;  // past the fingerprint
  while (at < shorter_bytes.size() && shorter_bytes[at] == good_bytes[at]) ++at;
  ASSERT_LT(at, good_bytes.size());
  const size_t count_offset = at;  // nq differs by one: its lowest (last) byte differs first
  std::vector<uint8_t> huge_bytes = good_bytes;
  ASSERT_GE(count_offset, 3u);
  huge_bytes[count_offset - 3] = 0x7f;
  huge_bytes[count_offset - 2] = 0xff;
  huge_bytes[count_offset - 1] = 0xff;
  huge_bytes[count_offset] = 0xff;
  for (int i = 0; i < kEach; ++i) {
    raw.publish("HBMPC_STATE", huge_bytes.data(), static_cast<unsigned>(huge_bytes.size()));
    ++huge;
    pace();
  }
  robot_state_t nan_state = good, inf_state = good, foreign = good;
  nan_state.qpos[7] = std::nan("");
  inf_state.qvel[2] = INFINITY;
  foreign.model_fingerprint ^= 0x5a5a;
  for (int i = 0; i < kEach; ++i) {
    raw.publish("HBMPC_STATE", &nan_state);
    raw.publish("HBMPC_STATE", &inf_state);
    raw.publish("HBMPC_STATE", &foreign);
    pace();
  }

  // Still up, still beating, bounded, and every undecodable message counted where it arrived.
  const int64_t flood_end = bus::WallMicros();
  ASSERT_TRUE(HandleUntil(
      bus,
      [&] {
        for (const auto& [name, pid] : pids) {
          if (!beats.count(name) || beats[name].utime < flood_end + 300000) return false;
        }
        return true;
      },
      20.0))
      << "a process stopped beating after the flood";
  for (Process* p : {&sim, &planner, &manager, &logger}) EXPECT_TRUE(p->Running());
  for (const auto& [name, pid] : pids) {
    const double grown = RssMb(pid) - rss_before[name];
    std::printf("%s: RSS %.1f MB before, grew %.1f MB\n", name.c_str(), rss_before[name], grown);
    EXPECT_LT(grown, 32.0) << name;
  }
  const int64_t state_junk = random_on["HBMPC_STATE"] + truncated + huge;
  EXPECT_EQ(Counter(beats["sim_server"], "plan_undecodable"), random_on["HBMPC_PLAN"]);
  EXPECT_EQ(Counter(beats["sim_server"], "command_undecodable"), random_on["HBMPC_EPISODE_COMMAND"]);
  EXPECT_EQ(Counter(beats["mpc_server"], "state_undecodable"), state_junk);
  EXPECT_EQ(Counter(beats["mpc_server"], "command_undecodable"), random_on["HBMPC_EPISODE_COMMAND"]);
  EXPECT_EQ(Counter(beats["task_manager"], "state_undecodable"), state_junk);
  EXPECT_EQ(Counter(beats["task_manager"], "heartbeat_undecodable"), random_on["HBMPC_HEARTBEAT"]);
  EXPECT_EQ(Counter(beats["task_manager"], "planner_status_undecodable"),
            random_on["HBMPC_PLANNER_STATUS"]);
  // The decodable but wrong states are refused, not used (counted under their own reasons).
  int64_t planner_rejected = 0, manager_rejected = 0;
  for (int i = 0; i < beats["mpc_server"].num_counters; ++i) {
    if (beats["mpc_server"].counter_names[i].rfind("state_rejected_", 0) == 0) {
      planner_rejected += beats["mpc_server"].counter_values[i];
    }
  }
  for (int i = 0; i < beats["task_manager"].num_counters; ++i) {
    if (beats["task_manager"].counter_names[i].rfind("state_rejected_", 0) == 0) {
      manager_rejected += beats["task_manager"].counter_values[i];
    }
  }
  EXPECT_GE(planner_rejected, 3 * kEach);
  EXPECT_GE(manager_rejected, 3 * kEach);
  std::printf("rejected decodable states: planner %lld, task manager %lld (sent %d)\n",
              static_cast<long long>(planner_rejected), static_cast<long long>(manager_rejected),
              3 * kEach);
  // The episode goes on: the sim keeps stepping under plans.
  const double time_after = last_state ? last_state->time : 0.0;
  HandleUntil(bus, [] { return false; }, 1.0);
  EXPECT_GT(last_state->time, time_after);

  manager.Signal(SIGTERM);
  EXPECT_EQ(manager.Wait(10.0).value_or(-1), 0);
  EXPECT_EQ(planner.Stop(), 0);
  EXPECT_EQ(sim.Stop(), 0);
  logger.Signal(SIGTERM);
  logger.Wait(10.0);
  EXPECT_TRUE(NothingLeftBehind(dir));
}

}  // namespace
}  // namespace hbmpc
