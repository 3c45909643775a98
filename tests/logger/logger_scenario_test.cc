// The logger with the real stack on a private bus: a recorded `hbmpc run` whose log reports the
// task manager's summary exactly, re-simulates bit for bit and plays through lcm-logplayer; and a
// recorder stopped with SIGTERM, then killed with SIGKILL, checked against the publishers'
// sequence numbers.

#include <gtest/gtest.h>
#include <signal.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <thread>

#include "bus/bus.h"
#include "bus/clock.h"
#include "logger/decoded_log.h"
#include "logger/report.h"
#include "tests/logger/recording_support.h"
#include "tests/scenario_support/bus_wait.h"
#include "tests/scenario_support/process.h"

namespace hbmpc::logger {
namespace {

namespace fs = std::filesystem;
using recording::ReadText;
using recording::RunToEnd;
using recording::TestDir;
using scenario::BinPath;
using scenario::Process;

class RecordedRun : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new fs::path(TestDir("run"));
    status_ = RunToEnd(
        {BinPath("hbmpc"), "run", std::string(HBMPC_SOURCE_DIR) + "/scenarios/push.yaml", "--set",
         "planner=scripted", "--set", "episode_seconds=1", "--out", (*dir_ / "out").string()},
        (*dir_ / "hbmpc.log").string());
  }
  static void TearDownTestSuite() { delete dir_; }
  static fs::path out() { return *dir_ / "out"; }
  static fs::path* dir_;
  static int status_;
};
fs::path* RecordedRun::dir_ = nullptr;
int RecordedRun::status_ = -1;

TEST_F(RecordedRun, ReportEqualsTheTaskManagersSummary) {
  ASSERT_EQ(status_, 0) << ReadText(*dir_ / "hbmpc.log");
  ASSERT_TRUE(fs::exists(out() / "run.lcmlog"));
  const fs::path report_path = *dir_ / "report.json";
  ASSERT_EQ(RunToEnd({BinPath("logger"), "report", (out() / "run.lcmlog").string(), "--out",
                      report_path.string()},
                     (*dir_ / "report.log").string()),
            0)
      << ReadText(*dir_ / "report.log");
  const auto summary = nlohmann::json::parse(ReadText(out() / "summary.json"));
  const auto report = nlohmann::json::parse(ReadText(report_path));
  int compared = 0;
  for (const auto& [key, value] : summary.items()) {
    if (std::find(kNotRecomputable.begin(), kNotRecomputable.end(), key) !=
        kNotRecomputable.end()) {
      EXPECT_FALSE(report.contains(key)) << key << " cannot come from a log";
      continue;
    }
    ASSERT_TRUE(report.contains(key)) << key;
    // Same JSON text: the same numbers to the last printed digit.
    EXPECT_EQ(report[key].dump(), value.dump()) << key;
    ++compared;
  }
  EXPECT_GE(compared, 25);
  EXPECT_EQ(summary["env_steps"], 50);
  EXPECT_EQ(report["log"]["sequence_gaps"], 0);
}

TEST_F(RecordedRun, ResimReproducesEveryStateBitForBit) {
  ASSERT_EQ(status_, 0);
  const std::string log = (*dir_ / "resim.log").string();
  EXPECT_EQ(RunToEnd({BinPath("logger"), "--lcm-url", scenario::TestBusUrl(7811), "resim",
                      (out() / "run.lcmlog").string()},
                     log),
            0)
      << ReadText(log);
  EXPECT_NE(ReadText(log).find("REPRODUCED: reproduced 5"), std::string::npos) << ReadText(log);
}

TEST_F(RecordedRun, CheckPassesAndLcmLogplayerDeliversEveryEvent) {
  ASSERT_EQ(status_, 0);
  const std::string path = (out() / "run.lcmlog").string();
  const std::string check_log = (*dir_ / "check.log").string();
  EXPECT_EQ(RunToEnd({BinPath("logger"), "check", path}, check_log), 0) << ReadText(check_log);

  const DecodedLog log = LoadLog(path, bus::Channels{});
  const std::string url = scenario::TestBusUrl(7812);
  bus::Bus bus(url);
  int64_t states = 0, plans = 0, statuses = 0;
  bus.Subscribe<hbmpc_msgs::robot_state_t>(
      "HBMPC_STATE", "state", [&](const auto&) { ++states; }, 100000);
  bus.Subscribe<hbmpc_msgs::plan_t>(
      "HBMPC_PLAN", "plan", [&](const auto&) { ++plans; }, 100000);
  bus.Subscribe<hbmpc_msgs::episode_status_t>(
      "HBMPC_EPISODE_STATUS", "status", [&](const auto&) { ++statuses; }, 100000);
  Process player({"/usr/bin/lcm-logplayer", "-l", url, "-s", "1", path},
                 (*dir_ / "logplayer.log").string());
  const int64_t want_states = log.per_channel.at("HBMPC_STATE");
  const int64_t want_plans = log.per_channel.at("HBMPC_PLAN");
  const int64_t want_statuses = log.per_channel.at("HBMPC_EPISODE_STATUS");
  // The player keeps the recording's own pace, and a loaded machine records a lockstep run slowly:
  // wait for the log's whole span, plus slack.
  const double span_s =
      log.events.empty() ? 0.0
                         : 1e-6 * static_cast<double>(log.events.back().timestamp -
                                                      log.events.front().timestamp);
  scenario::HandleUntil(
      bus,
      [&] { return states == want_states && plans == want_plans && statuses == want_statuses; },
      30 + span_s);
  EXPECT_EQ(player.Wait(10), 0);
  EXPECT_GT(span_s, 0.0);
  EXPECT_EQ(states, want_states);
  EXPECT_EQ(plans, want_plans);
  EXPECT_EQ(statuses, want_statuses);
  EXPECT_EQ(bus.counters().Get("state_undecodable"), 0);
}

// A lockstep episode of sim_server and the scripted planner, recorded; the sim runs 2 s of sim time
// and exits, then the recorder gets `stop_signal`.
DecodedLog RecordEpisode(const std::string& name, int stop_signal, int port) {
  const fs::path dir = TestDir(name);
  const std::string url = scenario::TestBusUrl(port);
  const std::string path = (dir / "run.lcmlog").string();
  Process recorder(
      {BinPath("logger"), "--lcm-url", url, "record", path, "--seed", "3", "--run-id", name},
      (dir / "logger.log").string());
  bus::Bus bus(url);
  bool logger_up = false;
  bus.Subscribe<hbmpc_msgs::heartbeat_t>(
      "HBMPC_HEARTBEAT", "hb",
      [&](const hbmpc_msgs::heartbeat_t& h) { logger_up |= h.process == "logger"; });
  EXPECT_TRUE(scenario::HandleUntil(
      bus, [&] { return logger_up; }, 10));
  Process planner({BinPath("scripted_planner"), "--lcm-url", url, "--scene", "stand"},
                  (dir / "planner.log").string());
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  const int sim_status = RunToEnd(
      {BinPath("sim_server"), "--lcm-url", url, "--scene", "stand", "--clock", "lockstep",
       "--plan-every", "5", "--publish-every", "5", "--autostart", "--max-sim-seconds", "2"},
      (dir / "sim.log").string(), 120);
  EXPECT_EQ(sim_status, 0);
  planner.Stop();
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  recorder.Signal(stop_signal);
  recorder.Wait(10);
  return LoadLog(path, bus::Channels{});
}

TEST(Recorder, SigtermWritesEveryMessageThePublishersNumbered) {
  const DecodedLog log = RecordEpisode("sigterm", SIGTERM, 7813);
  EXPECT_EQ(log.file.truncated_tail_bytes, 0);
  ASSERT_FALSE(log.events.empty());
  EXPECT_EQ(log.events.front().type, MessageType::kRunMetadata);
  ASSERT_NE(log.metadata(), nullptr);
  EXPECT_EQ(log.metadata()->seeds, std::vector<int64_t>{3});
  EXPECT_EQ(log.metadata()->run_id, "sigterm");
  // 2 s of 2 ms steps, a state every 5 steps: 200 boundaries plus the start state, each numbered
  // by the sim from 0 — all of them in the log, none missing.
  const StreamCount& states = log.sequences.streams().at("HBMPC_STATE");
  EXPECT_EQ(states.first_seq, 0);
  EXPECT_GE(states.last_seq, 200);
  EXPECT_EQ(states.gaps, 0);
  EXPECT_EQ(states.received - states.repeats, states.last_seq + 1);
  const StreamCount& plans = log.sequences.streams().at("HBMPC_PLAN");
  EXPECT_EQ(plans.first_seq, 0);
  EXPECT_EQ(plans.gaps, 0);
  EXPECT_EQ(plans.received, plans.last_seq + 1);
  EXPECT_EQ(log.sequences.total_gaps(), 0);
  EXPECT_EQ(log.undecodable_count(), 0);
  EXPECT_EQ(log.eventnum_gaps, 0);
  EXPECT_EQ(log.timestamps_backwards, 0);
}

TEST(Recorder, SigkillLeavesALogReadableUpToItsLastCompleteEvent) {
  const DecodedLog log = RecordEpisode("sigkill", SIGKILL, 7814);
  ASSERT_FALSE(log.events.empty());
  EXPECT_EQ(log.events.front().type, MessageType::kRunMetadata);
  // What reached the disk is a prefix of the run: numbered from 0, nothing missing inside it.
  EXPECT_EQ(log.events.front().eventnum, 0);
  EXPECT_EQ(log.eventnum_gaps, 0);
  EXPECT_EQ(log.undecodable_count(), 0);
  EXPECT_EQ(log.sequences.total_gaps(), 0);
  EXPECT_GT(log.per_channel.count("HBMPC_STATE"), 0u);
}

}  // namespace
}  // namespace hbmpc::logger
