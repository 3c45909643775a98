// Fault scenario 6 (issue 8): message loss and disorder. The sim and the task manager on one bus,
// mpc_server (iLQG) on another, and between them a seeded fault injector (tests/support/
// lossy_relay.cc) that drops 5 % of states and plans, sends 5 % twice and holds 5 % back behind the
// next one. Realtime Stand at a slowed clock, 4 s. Checked: the robot still stands, no stale or
// duplicate plan is ever applied — the plans refused as duplicates or stale are exactly those
// sent twice or held back — the planner received exactly the states the relay let through, and
// it planned from none of the repeated or overtaken ones: its state_duplicate and state_stale
// counters are exactly the states sent twice and held back, and its state_lost (and the sim's
// plan_lost) exactly those dropped.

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
#include "tests/support/bus_wait.h"
#include "tests/support/heartbeat_counter.h"
#include "tests/support/process.h"

namespace hbmpc {
namespace {

using hbmpc_msgs::heartbeat_t;
using reliability::FreshDir;
using reliability::NothingLeftBehind;
using reliability::Slurp;
using testing::BinPath;
using testing::Counter;
using testing::HandleUntil;
using testing::Process;

TEST(MessageLoss, StaleAndDuplicatePlansAreNeverAppliedAndStandHoldsAtFivePercent) {
  const std::string dir = FreshDir("loss");
  const std::string robot_url = testing::TestBusUrl(7897);
  const std::string planner_url = testing::TestBusUrl(7898);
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
  // A 0.5 s heartbeat: the task manager aborts after 3 silent periods, and on the loaded 2-core
  // machine the sim has been starved for 0.6 s.
  Process sim({BinPath("sim_server"), "--lcm-url", robot_url, "--clock", "realtime",
               "--realtime-rate", "0.25", "--publish-every", "10", "--heartbeat-period", "0.5"},
              dir + "/sim_server.log");
  Process planner({BinPath("mpc_server"), "--lcm-url", planner_url, "--planner", "ilqg", "--mode",
                   "realtime", "--task", "stand", "--threads", "2", "--setting", "horizon=0.2"},
                  dir + "/mpc_server.log");
  Process manager({BinPath("task_manager"), "--lcm-url", robot_url, "--task", "stand", "--protocol",
                   "extended", "--episode-seconds", "4", "--clock", "realtime", "--wait-for",
                   "sim_server,mpc_server", "--summary-json", dir + "/summary.json"},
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
  // Once the task manager has gone the sim is idle and the state path quiet: two heartbeats in a
  // row with the same state count have counted every state the relay sent.
  heartbeat_t planner_beat = beat_after(planner_beats, "mpc_server");
  for (int i = 0; i < 10; ++i) {
    const heartbeat_t next = beat_after(planner_beats, "mpc_server");
    const bool quiet = Counter(next, "state_received") == Counter(planner_beat, "state_received");
    planner_beat = next;
    if (quiet) break;
  }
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
  std::printf(
      "injected: %s\nsim: plan_accepted %lld, duplicate %lld, stale %lld; planner: state "
      "duplicate %lld, stale %lld; score %.2f\n",
      injected.dump().c_str(), static_cast<long long>(Counter(sim_beat, "plan_accepted")),
      static_cast<long long>(Counter(sim_beat, "plan_rejected_duplicate")),
      static_cast<long long>(Counter(sim_beat, "plan_rejected_stale")),
      static_cast<long long>(Counter(planner_beat, "state_duplicate")),
      static_cast<long long>(Counter(planner_beat, "state_stale")), summary["score"].get<double>());
  // The faults happened...
  EXPECT_GT(count("HBMPC_PLAN", "dropped"), 0);
  EXPECT_GT(count("HBMPC_PLAN", "duplicated"), 0);
  EXPECT_GT(count("HBMPC_PLAN", "released"), 0);
  EXPECT_GT(count("HBMPC_STATE", "dropped"), 0);
  EXPECT_GT(count("HBMPC_STATE", "duplicated"), 0);
  EXPECT_GT(count("HBMPC_STATE", "released"), 0);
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
  // What the relay dropped, or held back and never released, shows in the receivers' loss
  // counters (holes in the sequence numbers; a loss after the newest delivered leaves none).
  EXPECT_EQ(Counter(planner_beat, "state_lost"), count("HBMPC_STATE", "lost_before_newest"));
  EXPECT_EQ(Counter(sim_beat, "plan_lost"), count("HBMPC_PLAN", "lost_before_newest"));
  EXPECT_GT(count("HBMPC_STATE", "lost_before_newest"), 0);
  EXPECT_GT(count("HBMPC_PLAN", "lost_before_newest"), 0);
  // The planner heard the states let through (its last heartbeat may predate the last few).
  const int64_t delivered = count("HBMPC_STATE", "passed") + count("HBMPC_STATE", "forwarded") +
                            count("HBMPC_STATE", "duplicated") + count("HBMPC_STATE", "released");
  EXPECT_LE(Counter(planner_beat, "state_received"), delivered);
  EXPECT_GE(Counter(planner_beat, "state_received"), delivered - 5);
  // A state sent twice arrives right behind itself; one held back arrives behind the next, newer
  // one. The planner drops both, and counts each under its kind (states before the episode, which
  // the relay passes untouched, are neither).
  EXPECT_EQ(Counter(planner_beat, "state_duplicate"), count("HBMPC_STATE", "duplicated"));
  EXPECT_EQ(Counter(planner_beat, "state_stale"), count("HBMPC_STATE", "released"));
  // The robot still stands at 5 % loss.
  EXPECT_EQ(summary["terminated_by"], "time_limit") << summary.dump();
  EXPECT_FALSE(summary["fell"].get<bool>());
  EXPECT_GT(summary["score_per_1000"].get<double>(), 900.0);
  EXPECT_TRUE(NothingLeftBehind(dir));
}

// In lockstep the sim re-sends the state it waits on every heartbeat period (for a planner that
// came up after it went out). A planner slower than that period sees each re-send as a repeat:
// its state_duplicate is exactly the sim's state_resent, and nothing counts as lost.
TEST(MessageLoss, LockstepResendsAreTheRepeatsThePlannerCounts) {
  const std::string dir = FreshDir("resend");
  const std::string url = testing::TestBusUrl(7899);
  bus::Bus bus(url);
  std::map<std::string, heartbeat_t> beats;
  bus.Subscribe<heartbeat_t>(
      "HBMPC_HEARTBEAT", "heartbeat", [&](const heartbeat_t& h) { beats[h.process] = h; }, 1000);
  // Re-sends every 20 ms; one iLQG iteration over a 0.5 s horizon on one thread takes longer.
  Process sim({BinPath("sim_server"), "--lcm-url", url, "--clock", "lockstep", "--heartbeat-period",
               "0.02"},
              dir + "/sim_server.log");
  Process planner({BinPath("mpc_server"), "--lcm-url", url, "--planner", "ilqg", "--mode",
                   "lockstep", "--task", "stand", "--threads", "1", "--setting", "horizon=0.5"},
                  dir + "/mpc_server.log");
  Process manager({BinPath("task_manager"), "--lcm-url", url, "--task", "stand", "--protocol",
                   "extended", "--episode-seconds", "0.4", "--clock", "lockstep", "--wait-for",
                   "sim_server,mpc_server", "--summary-json", dir + "/summary.json"},
                  dir + "/task_manager.log");
  ASSERT_TRUE(HandleUntil(
      bus, [&] { return !manager.Running(); }, 120.0))
      << Slurp(dir + "/task_manager.log");
  ASSERT_EQ(manager.Wait(0.0), std::optional<int>(0)) << Slurp(dir + "/task_manager.log");
  // The sim has stopped (the episode ended): the next heartbeats of both count everything.
  const int64_t after = bus::WallMicros();
  ASSERT_TRUE(HandleUntil(
      bus,
      [&] {
        return beats.count("sim_server") && beats["sim_server"].utime > after &&
               beats.count("mpc_server") && beats["mpc_server"].utime > after;
      },
      10.0));
  const heartbeat_t sim_beat = beats["sim_server"], planner_beat = beats["mpc_server"];
  EXPECT_EQ(sim.Stop(), 0);
  EXPECT_EQ(planner.Stop(), 0);
  std::printf("sim state_resent %lld; planner state_duplicate %lld, state_lost %lld\n",
              static_cast<long long>(Counter(sim_beat, "state_resent")),
              static_cast<long long>(Counter(planner_beat, "state_duplicate")),
              static_cast<long long>(Counter(planner_beat, "state_lost")));
  EXPECT_GT(Counter(sim_beat, "state_resent"), 0);
  EXPECT_EQ(Counter(planner_beat, "state_duplicate"), Counter(sim_beat, "state_resent"));
  EXPECT_EQ(Counter(planner_beat, "state_stale"), 0);
  EXPECT_EQ(Counter(planner_beat, "state_lost"), 0);
  EXPECT_EQ(Counter(sim_beat, "plan_lost"), 0);
  EXPECT_TRUE(NothingLeftBehind(dir));
}

}  // namespace
}  // namespace hbmpc
