// Scenario 4 of issue 8: the logger SIGKILLed mid-episode and a new one started on a second file.
// The first file is readable up to its last complete event, the second opens with its own
// run_metadata_t and goes on, and `logger report FIRST SECOND` gives the whole episode: every
// protocol step either logged file holds scored exactly as the task manager scored it online, and
// the states published while no logger ran counted as gaps and missed steps, not hidden.
//
// Realtime at rate 0.5 with the scripted planner (cheap, so the task manager surely sees every
// state on the shared machine: the test requires that of the online summary). States are
// published every 10 physics steps, the Stand reward cadence, so each lost state is a lost step.

#include <gtest/gtest.h>
#include <signal.h>

#include <fstream>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "bus/bus.h"
#include "bus/channels.h"
#include "hbmpc_msgs/heartbeat_t.hpp"
#include "hbmpc_msgs/robot_state_t.hpp"
#include "logger/check.h"
#include "logger/decoded_log.h"
#include "logger/report.h"
#include "tests/reliability/run_dir.h"
#include "tests/support/bus_wait.h"
#include "tests/support/process.h"

namespace hbmpc {
namespace {

using hbmpc_msgs::heartbeat_t;
using hbmpc_msgs::robot_state_t;
using reliability::FreshDir;
using reliability::NothingLeftBehind;
using reliability::Slurp;
using testing::BinPath;
using testing::HandleUntil;
using testing::Process;

// The scripted planner's Stand falls at about 1.4 s; the logger is killed well before that, and
// the fall (a result) ends the episode.
constexpr double kRate = 0.5, kKillAt = 0.7, kEpisodeSeconds = 4.0, kRestartDelayS = 0.3;

TEST(LoggerRestart, KilledMidEpisodeAndRestartedTheTwoFilesReportTheWholeEpisodeWithTheGap) {
  const std::string dir = FreshDir("logger_restart");
  const std::string url = testing::TestBusUrl(7931);
  // What the launcher would hand the logger: the resolved scenario, which report scores under.
  std::ofstream(dir + "/scenario.yaml")
      << "task: stand\nplanner: scripted\nclock: realtime\nepisode_seconds: " << kEpisodeSeconds
      << "\n";
  bus::Bus bus(url);
  double sim_time = -1;
  std::set<int32_t> logger_pids;
  bus.Subscribe<robot_state_t>(
      "HBMPC_STATE", "state",
      [&](const robot_state_t& s) {
        if (s.episode_id == 1) sim_time = s.time;
      },
      10000);
  bus.Subscribe<heartbeat_t>(
      "HBMPC_HEARTBEAT", "heartbeat",
      [&](const heartbeat_t& h) {
        if (h.process == "logger") logger_pids.insert(h.pid);
      },
      1000);
  const auto record = [&](const std::string& file, const std::string& log) {
    return std::make_unique<Process>(
        std::vector<std::string>{BinPath("logger"), "--lcm-url", url, "record", dir + "/" + file,
                                 "--config-file", dir + "/scenario.yaml", "--flush-interval",
                                 "0.2"},
        dir + "/" + log);
  };
  auto first = record("run1.lcmlog", "logger1.log");
  ASSERT_TRUE(HandleUntil(
      bus, [&] { return logger_pids.count(first->pid()) > 0; }, 10.0));
  Process sim({BinPath("sim_server"), "--lcm-url", url, "--clock", "realtime", "--realtime-rate",
               std::to_string(kRate), "--publish-every", "10", "--heartbeat-period", "0.1"},
              dir + "/sim_server.log");
  Process planner({BinPath("scripted_planner"), "--lcm-url", url}, dir + "/scripted_planner.log");
  Process manager(
      {BinPath("task_manager"), "--lcm-url", url, "--task", "stand", "--episode-seconds",
       std::to_string(kEpisodeSeconds), "--clock", "realtime", "--wait-for",
       "sim_server,scripted_planner", "--summary-json", dir + "/summary.json"},
      dir + "/task_manager.log");

  ASSERT_TRUE(HandleUntil(
      bus, [&] { return sim_time >= kKillAt || !manager.Running(); }, 60.0));
  ASSERT_TRUE(manager.Running()) << Slurp(dir + "/task_manager.log");
  first->Signal(SIGKILL);
  first->Wait(5.0);
  const double killed_at = sim_time;
  // An operator's restart is not instant: some states go unrecorded for certain.
  HandleUntil(
      bus, [] { return false; }, kRestartDelayS);
  auto second = record("run2.lcmlog", "logger2.log");
  ASSERT_TRUE(HandleUntil(
      bus, [&] { return logger_pids.count(second->pid()) > 0; }, 10.0));
  const double second_up_at = sim_time;
  ASSERT_TRUE(HandleUntil(
      bus, [&] { return !manager.Running(); }, 60.0));
  ASSERT_EQ(manager.Wait(0.0), std::optional<int>(0)) << Slurp(dir + "/task_manager.log");
  EXPECT_EQ(planner.Stop(), 0);
  EXPECT_EQ(sim.Stop(), 0);
  EXPECT_EQ(second->Stop(10.0), 0) << Slurp(dir + "/logger2.log");
  std::ifstream summary_file(dir + "/summary.json");
  const nlohmann::json online = nlohmann::json::parse(summary_file);
  // The comparison below needs an online score over every state.
  ASSERT_EQ(online["reward_steps_missed"], 0) << online.dump();
  ASSERT_EQ(online["state_gaps"], 0) << online.dump();

  // The killed logger's file: usable up to its last complete event (a SIGKILL may cut one).
  const logger::DecodedLog log1 = logger::LoadLog(dir + "/run1.lcmlog", bus::Channels{});
  EXPECT_EQ(logger::UsableProblem(log1, dir + "/run1.lcmlog", /*allow_truncated=*/true), "");
  ASSERT_NE(log1.metadata(), nullptr);
  // The new one's: its own metadata first, then the run goes on after the first file's states.
  const logger::DecodedLog log2 = logger::LoadLog(dir + "/run2.lcmlog", bus::Channels{});
  ASSERT_FALSE(log2.events.empty());
  EXPECT_TRUE(std::holds_alternative<hbmpc_msgs::run_metadata_t>(log2.events.front().message));
  EXPECT_EQ(logger::UsableProblem(log2, dir + "/run2.lcmlog", false), "");
  const auto last_state_seq = [](const logger::DecodedLog& log, bool first_one) {
    int64_t seq = -1;
    for (const auto& e : log.events) {
      const auto* s = std::get_if<robot_state_t>(&e.message);
      if (!s || s->episode_id != 1) continue;
      seq = s->seq;
      if (first_one) break;
    }
    return seq;
  };
  const int64_t end1 = last_state_seq(log1, false), start2 = last_state_seq(log2, true);
  ASSERT_GE(end1, 0);
  ASSERT_GT(start2, end1 + 1) << "no state was lost: the restart was not in the middle";

  // The report over both files, as an operator would run it.
  Process report_cmd({BinPath("logger"), "report", dir + "/run1.lcmlog", dir + "/run2.lcmlog",
                      "--allow-truncated", "--out", dir + "/report.json"},
                     dir + "/report.log");
  ASSERT_EQ(report_cmd.Wait(60.0), std::optional<int>(0)) << Slurp(dir + "/report.log");
  std::ifstream report_file(dir + "/report.json");
  const nlohmann::json report = nlohmann::json::parse(report_file);
  EXPECT_EQ(report["terminated_by"], online["terminated_by"]);
  EXPECT_EQ(report["env_steps"], online["env_steps"]);
  EXPECT_EQ(report["state_gaps"], start2 - end1 - 1);
  EXPECT_EQ(report["log"]["streams"]["HBMPC_STATE"]["gaps"], start2 - end1 - 1);
  EXPECT_EQ(report["log"]["files"].size(), 2u);
  EXPECT_EQ(report["log"]["events_per_channel"]["HBMPC_RUN_METADATA"], 1) << report["log"].dump();

  // Every protocol step the files hold was scored as online; the rest are counted as missed.
  const int cadence = online["physics_steps_per_reward"];
  const int64_t env_steps = online["env_steps"];
  std::vector<int64_t> logged_steps;
  for (const auto* log : {&log1, &log2}) {
    for (const auto& e : log->events) {
      const auto* s = std::get_if<robot_state_t>(&e.message);
      if (!s || s->episode_id != 1 || s->physics_step <= 0 || s->physics_step % cadence) continue;
      const int64_t step = s->physics_step / cadence;
      if (step > env_steps || (!logged_steps.empty() && step <= logged_steps.back())) continue;
      logged_steps.push_back(step);
    }
  }
  const std::vector<double> online_rewards = online["rewards"];
  const std::vector<double> report_rewards = report["rewards"];
  ASSERT_EQ(report_rewards.size(), logged_steps.size());
  double expected_score = 0;
  for (size_t i = 0; i < logged_steps.size(); ++i) {
    EXPECT_EQ(report_rewards[i], online_rewards[logged_steps[i] - 1]) << "step " << logged_steps[i];
    expected_score += online_rewards[logged_steps[i] - 1];
  }
  const int64_t missed = env_steps - static_cast<int64_t>(logged_steps.size());
  EXPECT_GT(missed, 0);
  EXPECT_EQ(report["reward_steps_missed"], missed);
  EXPECT_EQ(report["score"].get<double>(), expected_score);

  std::cout << "logger killed at sim t = " << killed_at
            << " s, the new one up at t = " << second_up_at << " s; first file "
            << log1.events.size() << " events (cut-off tail " << log1.file.truncated_tail_bytes
            << " bytes), second " << log2.events.size() << "; states lost " << start2 - end1 - 1
            << ", protocol steps missed " << missed << " of " << env_steps << "; score online "
            << online["score"] << ", from the logs " << report["score"] << " ("
            << online["terminated_by"] << ")\n";
  EXPECT_TRUE(NothingLeftBehind(dir));
}

}  // namespace
}  // namespace hbmpc
