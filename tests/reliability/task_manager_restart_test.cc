// Scenario 2 of issue 8: the task manager SIGKILLed mid-episode in lockstep and started again with
// the same command line resumes the episode from its checkpoint, and scores exactly what the same
// seed scores without the restart.
//
// iLQG with a short horizon (one iteration per state) holds Stand and is deterministic in lockstep;
// with --wait-for-episode-status the whole run is. (The scripted planner would be faster, but it
// lets the robot fall within 1.4 s, too fast to kill the task manager mid-episode reliably.)

#include <gtest/gtest.h>
#include <signal.h>

#include <fstream>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "bus/bus.h"
#include "hbmpc_msgs/episode_command_t.hpp"
#include "hbmpc_msgs/episode_status_t.hpp"
#include "hbmpc_msgs/robot_state_t.hpp"
#include "tests/reliability/run_dir.h"
#include "tests/support/bus_wait.h"
#include "tests/support/process.h"

namespace hbmpc {
namespace {

using hbmpc_msgs::episode_command_t;
using hbmpc_msgs::episode_status_t;
using reliability::FreshDir;
using reliability::NothingLeftBehind;
using reliability::Slurp;
using testing::BinPath;
using testing::HandleUntil;
using testing::Process;

constexpr double kEpisodeSeconds = 4.0;  // 200 protocol steps
constexpr int64_t kSteps = 200;

// sim_server (lockstep, waiting for episode status), iLQG and a task manager with
// a checkpoint, on a bus of their own, and a test bus watching the episode.
class LockstepStand {
 public:
  LockstepStand(int port, std::string dir)
      : url_(testing::TestBusUrl(port)), dir_(dir), bus_(url_) {
    bus_.Subscribe<episode_status_t>(
        "HBMPC_EPISODE_STATUS", "status",
        [this](const episode_status_t& s) { env_step_ = std::max(env_step_, s.env_step); }, 10000);
    bus_.Subscribe<episode_command_t>(
        "HBMPC_EPISODE_COMMAND", "command",
        [this](const episode_command_t& c) { resets_ += c.command == episode_command_t::RESET; },
        1000);
    bus_.Subscribe<hbmpc_msgs::robot_state_t>(
        "HBMPC_STATE", "state",
        [this](const hbmpc_msgs::robot_state_t& s) {
          if (s.episode_id != 1) return;
          physics_step_ = std::max(physics_step_, s.physics_step);
          ++states_;
        },
        10000);
    sim_ = std::make_unique<Process>(
        std::vector<std::string>{BinPath("sim_server"), "--lcm-url", url_, "--clock", "lockstep",
                                 "--plan-every", "10", "--publish-every", "10",
                                 "--wait-for-episode-status", "--heartbeat-period", "0.1"},
        dir_ + "/sim_server.log");
    planner_ = std::make_unique<Process>(
        std::vector<std::string>{BinPath("mpc_server"), "--lcm-url", url_, "--planner", "ilqg",
                                 "--mode", "lockstep", "--iterations", "1", "--task", "stand",
                                 "--cost", "shaped", "--threads", "2", "--setting", "horizon=0.2"},
        dir_ + "/mpc_server.log");
    StartManager();
  }

  // The same command line every time, as an operator (or a supervisor) would restart it.
  void StartManager() {
    ++manager_starts_;
    manager_ = std::make_unique<Process>(
        std::vector<std::string>{BinPath("task_manager"), "--lcm-url", url_, "--task", "stand",
                                 "--episode-seconds", std::to_string(kEpisodeSeconds), "--seed",
                                 "5", "--clock", "lockstep", "--wait-for", "sim_server,mpc_server",
                                 "--checkpoint", dir_ + "/checkpoint.json", "--summary-json",
                                 dir_ + "/summary.json"},
        dir_ + "/task_manager_" + std::to_string(manager_starts_) + ".log");
  }

  // Handles messages for `seconds`.
  void Watch(double seconds) {
    HandleUntil(
        bus_, [] { return false; }, seconds);
  }
  bool WaitForStep(int64_t step, double timeout_s) {
    return HandleUntil(
        bus_, [&] { return env_step_ >= step; }, timeout_s);
  }
  std::optional<int> WaitForManager(double timeout_s) {
    HandleUntil(
        bus_, [&] { return !manager_->Running(); }, timeout_s);
    return manager_->Wait(0.0);
  }
  nlohmann::json Summary() const {
    std::ifstream in(dir_ + "/summary.json");
    return nlohmann::json::parse(in);
  }
  // The checkpoint's last line: JSON lines, each with the episode's counters as they were then
  // (task_manager/checkpoint.h).
  nlohmann::json Checkpoint() const {
    std::ifstream in(dir_ + "/checkpoint.json");
    std::string line, last;
    while (std::getline(in, line)) {
      if (in.eof()) break;  // a torn last line (no newline)
      last = line;
    }
    return nlohmann::json::parse(last);
  }
  std::string ManagerLog() const {
    return Slurp(dir_ + "/task_manager_" + std::to_string(manager_starts_) + ".log");
  }

  int64_t env_step() const { return env_step_; }
  int64_t physics_step() const { return physics_step_; }
  int64_t states() const { return states_; }
  int resets() const { return resets_; }
  Process& manager() { return *manager_; }
  Process& sim() { return *sim_; }
  Process& planner() { return *planner_; }

 private:
  std::string url_, dir_;
  bus::Bus bus_;
  int64_t env_step_ = 0;
  int64_t physics_step_ = 0;
  int64_t states_ = 0;
  int resets_ = 0;
  int manager_starts_ = 0;
  std::unique_ptr<Process> sim_, planner_, manager_;
};

TEST(TaskManagerRestart, KilledTwiceMidEpisodeTheResumedEpisodeScoresExactlyTheSame) {
  // A: the episode without a restart.
  const std::string dir_a = FreshDir("tm_straight");
  nlohmann::json straight;
  {
    LockstepStand a(7911, dir_a);
    ASSERT_EQ(a.WaitForManager(120.0), std::optional<int>(0)) << a.ManagerLog();
    straight = a.Summary();
    EXPECT_EQ(a.resets(), 1);
    EXPECT_EQ(a.planner().Stop(), 0);
    EXPECT_EQ(a.sim().Stop(), 0);
  }
  ASSERT_EQ(straight["env_steps"], kSteps) << straight.dump();
  ASSERT_EQ(straight["terminated_by"], "time_limit");

  // B: the same episode, the task manager SIGKILLed at two points and started again each time.
  const std::string dir_b = FreshDir("tm_restarted");
  LockstepStand b(7912, dir_b);
  std::vector<int64_t> saved_at;
  for (int64_t kill_at : {kSteps / 4, kSteps * 2 / 3}) {
    ASSERT_TRUE(b.WaitForStep(kill_at, 120.0)) << b.ManagerLog();
    b.manager().Signal(SIGKILL);
    ASSERT_EQ(b.manager().Wait(5.0), std::optional<int>(128 + SIGKILL));
    const int64_t saved = b.Checkpoint()["episode"]["env_step"].get<int64_t>();
    ASSERT_LT(saved, kSteps) << "the episode ended before the kill: the test proves nothing";
    saved_at.push_back(saved);
    // While it is down the sim waits at a boundary (the next one, if the last status got out),
    // re-sending the state it awaits every heartbeat period (0.1 s).
    b.Watch(0.2);
    const int64_t waiting_at = b.physics_step(), states = b.states();
    b.Watch(0.5);
    EXPECT_EQ(b.physics_step(), waiting_at) << "the sim stepped on without the task manager";
    EXPECT_GE(b.states() - states, 3) << "the sim did not re-send the awaited state";
    EXPECT_LE(waiting_at, (saved + 1) * 10) << "the sim is past a step the checkpoint lacks";
    b.StartManager();
  }
  ASSERT_EQ(b.WaitForManager(120.0), std::optional<int>(0)) << b.ManagerLog();
  EXPECT_NE(b.ManagerLog().find("resuming episode 1 from checkpoint"), std::string::npos)
      << b.ManagerLog();
  EXPECT_EQ(b.resets(), 1) << "a restarted task manager reset the sim";
  const nlohmann::json resumed = b.Summary();

  EXPECT_EQ(resumed["env_steps"], straight["env_steps"]);
  EXPECT_EQ(resumed["terminated_by"], straight["terminated_by"]);
  // Doubles compared exactly: the same rewards, not close ones.
  EXPECT_EQ(resumed["score"].get<double>(), straight["score"].get<double>());
  EXPECT_EQ(resumed["rewards"], straight["rewards"]);
  EXPECT_EQ(resumed["smoothness"].get<double>(), straight["smoothness"].get<double>());
  EXPECT_EQ(resumed["min_pelvis_height"].get<double>(),
            straight["min_pelvis_height"].get<double>());
  EXPECT_EQ(resumed["fall_time"], straight["fall_time"]);
  EXPECT_EQ(resumed["reward_steps_missed"], 0);
  std::cout << "killed after protocol steps " << saved_at[0] << " and " << saved_at[1]
            << " (checkpointed); score " << resumed["score"] << " vs " << straight["score"]
            << " without the restart; state gaps " << resumed["state_gaps"] << ", wall "
            << resumed["wall_seconds"] << " s vs " << straight["wall_seconds"] << " s, planner "
            << "iterations " << resumed["planner_iterations"] << " vs "
            << straight["planner_iterations"] << "\n";
  EXPECT_EQ(b.planner().Stop(), 0);
  EXPECT_EQ(b.sim().Stop(), 0);
  EXPECT_TRUE(NothingLeftBehind(dir_b));
}

// A checkpoint of the same episode id but another seed is refused before anything is sent, naming
// the field; the checkpoint is left as it was.
TEST(TaskManagerRestart, ACheckpointOfAnotherEpisodeUnderTheSameIdIsRefused) {
  const std::string dir = FreshDir("tm_other_seed");
  const std::string checkpoint = dir + "/checkpoint.json";
  {
    LockstepStand a(7913, dir);
    ASSERT_EQ(a.WaitForManager(120.0), std::optional<int>(0)) << a.ManagerLog();
    EXPECT_EQ(a.planner().Stop(), 0);
    EXPECT_EQ(a.sim().Stop(), 0);
  }
  const std::string saved = Slurp(checkpoint);
  Process other({BinPath("task_manager"), "--lcm-url", testing::TestBusUrl(7913), "--task", "stand",
                 "--episode-seconds", std::to_string(kEpisodeSeconds), "--seed", "6", "--wait-for",
                 "sim_server", "--ready-timeout", "1", "--checkpoint", checkpoint},
                dir + "/other.log");
  EXPECT_EQ(other.Wait(30.0), std::optional<int>(2));
  const std::string log = Slurp(dir + "/other.log");
  EXPECT_NE(log.find("seed: saved 5, flags 6"), std::string::npos) << log;
  EXPECT_EQ(Slurp(checkpoint), saved);
}

}  // namespace
}  // namespace hbmpc
