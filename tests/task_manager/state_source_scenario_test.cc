// task_manager as a real process on a private bus, beside a state estimator: this test plays the
// sim, the estimator and the planner (their heartbeats, the sim's true states, estimates). The
// score is the sim's truth only — an estimate on the state channel is rejected and counted, and
// does not pass for the sim's answer to the reset — and of the processes waited for only the
// planner is re-sent the episode when it comes up again mid-episode, not the estimator.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <lcm/lcm-cpp.hpp>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "bus/bus.h"
#include "bus/clock.h"
#include "hbmpc_msgs/episode_command_t.hpp"
#include "hbmpc_msgs/heartbeat_t.hpp"
#include "hbmpc_msgs/robot_state_t.hpp"
#include "model/model.h"
#include "sim_server/simulation.h"
#include "tests/support/bus_wait.h"
#include "tests/support/process.h"

namespace hbmpc {
namespace {

using hbmpc_msgs::episode_command_t;
using hbmpc_msgs::heartbeat_t;
using hbmpc_msgs::robot_state_t;

class TaskManagerStateSource : public ::testing::Test {
 protected:
  TaskManagerStateSource()
      : url_(testing::TestBusUrl(7731)),
        dir_(std::filesystem::temp_directory_path() /
             ("tm_state_source_" + std::to_string(getpid()))),
        bus_(url_),
        raw_(url_),
        sim_(model::LoadModel(model::ResolveScene("stand"))) {
    std::filesystem::create_directories(dir_);
    bus_.Subscribe<episode_command_t>(
        "HBMPC_EPISODE_COMMAND", "command",
        [this](const episode_command_t& c) { commands_.push_back(c); }, 1000);
    bus_.Subscribe<heartbeat_t>("HBMPC_HEARTBEAT", "heartbeat", [this](const heartbeat_t& h) {
      if (h.process == "task_manager") manager_beat_ = h;
    });
  }
  ~TaskManagerStateSource() override { std::filesystem::remove_all(dir_); }

  // Handles the bus for `seconds`, beating for the three peers every 0.1 s.
  void Pump(double seconds) {
    const double end = bus::MonotonicSeconds() + seconds;
    while (bus::MonotonicSeconds() < end) {
      if (bus::MonotonicSeconds() - last_beat_ > 0.1) {
        for (const auto& [process, pid] : pids_) Beat(process, pid);
        last_beat_ = bus::MonotonicSeconds();
      }
      bus_.HandleFor(0.01);
    }
  }
  bool PumpUntil(const std::function<bool()>& done, double timeout_s) {
    const double end = bus::MonotonicSeconds() + timeout_s;
    while (!done()) {
      if (bus::MonotonicSeconds() > end) return false;
      Pump(0.02);
    }
    return true;
  }
  void Beat(const std::string& process, int32_t pid) {
    heartbeat_t h{};
    h.utime = bus::WallMicros();
    h.process = process;
    h.pid = pid;
    h.period_s = 0.5;
    h.state = heartbeat_t::RUNNING;
    h.detail = "stand-in";
    raw_.publish("HBMPC_HEARTBEAT", &h);
  }
  int Count(int8_t command) const {
    int n = 0;
    for (const episode_command_t& c : commands_) n += c.command == command ? 1 : 0;
    return n;
  }
  int64_t ManagerCounter(const std::string& name) const {
    for (int i = 0; i < manager_beat_.num_counters; ++i) {
      if (manager_beat_.counter_names[i] == name) return manager_beat_.counter_values[i];
    }
    return 0;
  }
  // The sim's state as it is, with the given seq; as an estimate, with the base 5 cm off.
  robot_state_t Truth(int64_t seq) {
    robot_state_t s{};
    sim_.FillState(&s);
    s.seq = seq;
    return s;
  }
  robot_state_t Estimate(int64_t seq) {
    robot_state_t s = Truth(seq);
    s.source = robot_state_t::SOURCE_ESTIMATE;
    s.qpos[2] += 0.05;
    return s;
  }

  std::string url_;
  std::filesystem::path dir_;
  bus::Bus bus_;
  lcm::LCM raw_;
  sim_server::Simulation sim_;
  std::map<std::string, int32_t> pids_ = {
      {"sim_server", 1001}, {"state_estimator", 1002}, {"mpc_server", 1003}};
  double last_beat_ = -1;
  std::vector<episode_command_t> commands_;
  heartbeat_t manager_beat_{};
};

TEST_F(TaskManagerStateSource, ScoresOnlyTheTruthAndReannouncesOnlyToThePlanner) {
  const std::string summary = (dir_ / "summary.json").string();
  testing::Process manager(
      {testing::BinPath("task_manager"), "--lcm-url", url_, "--task", "stand", "--protocol",
       "paper", "--episode-seconds", "0.02", "--clock", "realtime", "--wait-for",
       "sim_server,state_estimator,mpc_server", "--summary-json", summary},
      (dir_ / "task_manager.log").string());
  ASSERT_TRUE(PumpUntil([&] { return Count(episode_command_t::RESET) > 0; }, 20));
  const episode_command_t reset = commands_.front();
  sim_.Reset({.episode_id = reset.episode_id,
              .seed = static_cast<uint64_t>(reset.seed),
              .noise = reset.reset_noise});

  // An estimate of the reset state is not the sim's answer: no START.
  robot_state_t estimate = Estimate(0);
  raw_.publish("HBMPC_STATE", &estimate);
  Pump(0.3);
  EXPECT_EQ(Count(episode_command_t::START), 0);
  int64_t seq = 1;
  robot_state_t truth = Truth(seq++);
  raw_.publish("HBMPC_STATE", &truth);
  ASSERT_TRUE(PumpUntil([&] { return Count(episode_command_t::START) > 0; }, 10));

  // The estimator restarted (a new pid) is not re-sent the episode; the planner restarted is.
  const int set_targets = Count(episode_command_t::SET_TARGET);
  pids_["state_estimator"] = 2002;
  Pump(0.5);
  EXPECT_EQ(Count(episode_command_t::SET_TARGET), set_targets);
  pids_["mpc_server"] = 2003;
  ASSERT_TRUE(
      PumpUntil([&] { return Count(episode_command_t::SET_TARGET) == set_targets + 1; }, 5));

  // Ten physics steps, each published as the truth and as an estimate: ten protocol steps scored
  // (the paper protocol's reward at every step), ten estimates rejected.
  for (int step = 0; step < 10; ++step) {
    sim_.Step();
    truth = Truth(seq);
    estimate = Estimate(seq + 1);
    seq += 2;
    raw_.publish("HBMPC_STATE", &estimate);
    raw_.publish("HBMPC_STATE", &truth);
    Pump(0.02);
  }
  ASSERT_EQ(manager.Wait(10).value_or(-1), 0);
  std::ifstream in(summary);
  ASSERT_TRUE(in.good()) << summary;
  const nlohmann::json json = nlohmann::json::parse(in);
  EXPECT_EQ(json.at("env_steps"), 10);
  EXPECT_EQ(json.at("terminated_by"), "time_limit");
  EXPECT_EQ(json.at("messages").at("state"), 10);  // the scored states, the truth's
  // Its last heartbeat, published as it stopped, counts every estimate.
  ASSERT_TRUE(PumpUntil([&] { return ManagerCounter("state_rejected_not_truth") == 11; }, 2))
      << ManagerCounter("state_rejected_not_truth");
}

}  // namespace
}  // namespace hbmpc
