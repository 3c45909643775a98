// Fault scenario 6 (issue 8): message loss and disorder. The sim and the task manager on one bus,
// mpc_server (iLQG) on another, and between them a seeded fault injector (tests/fixtures/
// lossy_relay.cc) that drops 5 % of states and plans, sends 5 % twice and holds 5 % back behind the
// next one. Realtime Stand at a slowed clock, 4 s. Checked: the robot still stands, no stale or
// duplicate plan is ever applied — the plans refused as duplicates or stale are exactly those
// sent twice or held back — and the planner received exactly the
// states the relay let through.

#include <gtest/gtest.h>
#include <signal.h>

#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "bus/bus.h"
#include "hbmpc_msgs/heartbeat_t.hpp"
#include "hbmpc_msgs/robot_state_t.hpp"
#include "tests/reliability/run_dir.h"
#include "tests/scenario_support/bus_wait.h"
#include "tests/scenario_support/heartbeat_counter.h"
#include "tests/scenario_support/process.h"

namespace hbmpc {
namespace {

using hbmpc_msgs::heartbeat_t;
using reliability::FreshDir;
using reliability::NothingLeftBehind;
using reliability::Slurp;
using scenario::BinPath;
using scenario::Counter;
using scenario::HandleUntil;
using scenario::Process;

TEST(MessageLoss, StaleAndDuplicatePlansAreNeverAppliedAndStandHoldsAtFivePercent) {
  const std::string dir = FreshDir("loss");
  const std::string robot_url = scenario::TestBusUrl(7897);
  const std::string planner_url = scenario::TestBusUrl(7898);
  bus::Bus robot_bus(robot_url), planner_bus(planner_url);
  std::map<std::string, heartbeat_t> robot_beats, planner_beats;
  robot_bus.Subscribe<heartbeat_t>(
      "HBMPC_HEARTBEAT", "heartbeat", [&](const heartbeat_t& h) { robot_beats[h.process] = h; },
      1000);
  planner_bus.Subscribe<heartbeat_t>(
      "HBMPC_HEARTBEAT", "heartbeat", [&](const heartbeat_t& h) { planner_beats[h.process] = h; },
      1000);

  Process relay({BinPath("lossy_relay"), "--robot-url", robot_url, "--planner-url", planner_url,
                 "--drop", "0.05", "--duplicate", "0.05", "--reorder", "0.05", "--seed", "3",
                 "--report", dir + "/relay.json"},
                dir + "/relay.log");
  Process sim({BinPath("sim_server"), "--lcm-url", robot_url, "--clock", "realtime",
               "--realtime-rate", "0.25", "--publish-every", "10", "--heartbeat-period", "0.2"},
              dir + "/sim_server.log");
  Process planner({BinPath("mpc_server"), "--lcm-url", planner_url, "--planner", "ilqg", "--mode",
                   "realtime", "--task", "stand", "--threads", "2", "--setting", "horizon=0.2"},
                  dir + "/mpc_server.log");
  Process manager({BinPath("task_manager"), "--lcm-url", robot_url, "--task", "stand",
                   "--protocol", "extended", "--episode-seconds", "4", "--clock", "realtime",
                   "--wait-for", "sim_server,mpc_server", "--summary-json", dir + "/summary.json"},
                  dir + "/task_manager.log");
  ASSERT_TRUE(HandleUntil(
      robot_bus,
      [&] {
        planner_bus.HandlePending();
        return !manager.Running();
      },
      120.0))
      << Slurp(dir + "/task_manager.log");
  ASSERT_EQ(manager.Wait(0.0), std::optional<int>(0)) << Slurp(dir + "/task_manager.log");
  // The planner keeps answering the last state after the episode, so its plans still flow: take
  // its heartbeat, stop it, and only then the sim's, so that every plan the relay forwarded has
  // been counted by the sim. The relay stops last, so that it saw everything.
  const auto beat_after = [&](std::map<std::string, heartbeat_t>& beats, const char* process) {
    const int64_t after = bus::WallMicros();
    HandleUntil(
        robot_bus,
        [&] {
          planner_bus.HandlePending();
          return beats.count(process) && beats[process].utime > after;
        },
        10.0);
    return beats[process];
  };
  const heartbeat_t planner_beat = beat_after(planner_beats, "mpc_server");
  EXPECT_EQ(planner.Stop(), 0);
  const heartbeat_t sim_beat = beat_after(robot_beats, "sim_server");
  EXPECT_EQ(sim.Stop(), 0);
  relay.Signal(SIGTERM);
  ASSERT_EQ(relay.Wait(10.0), std::optional<int>(0)) << Slurp(dir + "/relay.log");

  std::ifstream report_file(dir + "/relay.json");
  const nlohmann::json injected = nlohmann::json::parse(report_file);
  std::ifstream summary_file(dir + "/summary.json");
  const nlohmann::json summary = nlohmann::json::parse(summary_file);
  const auto count = [&](const char* channel, const char* what) {
    return injected[channel].value(what, int64_t{0});
  };
  std::printf("injected: %s\nsim: plan_accepted %lld, duplicate %lld, stale %lld; score %.2f\n",
              injected.dump().c_str(),
              static_cast<long long>(Counter(sim_beat, "plan_accepted")),
              static_cast<long long>(Counter(sim_beat, "plan_rejected_duplicate")),
              static_cast<long long>(Counter(sim_beat, "plan_rejected_stale")),
              summary["score"].get<double>());
  // The faults happened...
  EXPECT_GT(count("HBMPC_PLAN", "dropped"), 0);
  EXPECT_GT(count("HBMPC_PLAN", "duplicated"), 0);
  EXPECT_GT(count("HBMPC_PLAN", "released"), 0);
  EXPECT_GT(count("HBMPC_STATE", "dropped"), 0);
  // ...and none of the stale or repeated plans was applied.
  // A plan released behind a newer one is refused as stale when the newer answers a later state,
  // as a duplicate when it answers the same state (a realtime planner sends several per state):
  // together they are exactly what was repeated or held back.
  EXPECT_EQ(Counter(sim_beat, "plan_rejected_duplicate") + Counter(sim_beat, "plan_rejected_stale"),
            count("HBMPC_PLAN", "duplicated") + count("HBMPC_PLAN", "released"));
  EXPECT_GE(Counter(sim_beat, "plan_rejected_duplicate"), count("HBMPC_PLAN", "duplicated"));
  EXPECT_LE(Counter(sim_beat, "plan_accepted"),
            count("HBMPC_PLAN", "forwarded") + count("HBMPC_PLAN", "passed"));
  EXPECT_GT(Counter(sim_beat, "plan_accepted"), count("HBMPC_PLAN", "forwarded") / 2);
  // The planner heard the states let through (its last heartbeat may predate the last few).
  const int64_t delivered = count("HBMPC_STATE", "passed") + count("HBMPC_STATE", "forwarded") +
                            count("HBMPC_STATE", "duplicated") + count("HBMPC_STATE", "released");
  EXPECT_LE(Counter(planner_beat, "state_received"), delivered);
  EXPECT_GE(Counter(planner_beat, "state_received"), delivered - 5);
  // The robot still stands at 5 % loss.
  EXPECT_EQ(summary["terminated_by"], "time_limit") << summary.dump();
  EXPECT_FALSE(summary["fell"].get<bool>());
  EXPECT_GT(summary["score_per_1000"].get<double>(), 900.0);
  EXPECT_TRUE(NothingLeftBehind(dir));
}

}  // namespace
}  // namespace hbmpc
