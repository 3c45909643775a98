// Scenario 3 of issue 8: the planner swapped mid-episode. The iLQG mpc_server is stopped (SIGTERM)
// halfway through a realtime Stand and a sampling one started in its place; the episode goes on,
// and the recording shows iLQG plans, then sampling plans, both applied by the sim, and both
// planning with the cost parameter the task manager was given (the new planner gets it from the
// task manager's re-announcement, since only the RESET carried it).
//
// Realtime, slowed (--realtime-rate 0.25) so that iLQG keeps up on the shared 2-core machine (see
// NOTES.md).

#include <gtest/gtest.h>
#include <signal.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "bus/bus.h"
#include "bus/channels.h"
#include "hbmpc_msgs/heartbeat_t.hpp"
#include "hbmpc_msgs/plan_t.hpp"
#include "hbmpc_msgs/planner_status_t.hpp"
#include "hbmpc_msgs/robot_state_t.hpp"
#include "logger/decoded_log.h"
#include "tests/reliability/run_dir.h"
#include "tests/support/bus_wait.h"
#include "tests/support/heartbeat_counter.h"
#include "tests/support/process.h"

namespace hbmpc {
namespace {

using hbmpc_msgs::heartbeat_t;
using hbmpc_msgs::plan_t;
using hbmpc_msgs::planner_status_t;
using hbmpc_msgs::robot_state_t;
using reliability::FreshDir;
using reliability::NothingLeftBehind;
using reliability::Slurp;
using testing::BinPath;
using testing::Counter;
using testing::HandleUntil;
using testing::Process;

constexpr double kRate = 0.25, kSwapAt = 1.5, kEpisodeSeconds = 3.5;
constexpr double kHeadHeight = 1.6;  // the cost's default is 1.65

double Goal(const planner_status_t& s, const std::string& name) {
  for (int i = 0; i < s.num_goals; ++i) {
    if (s.goal_names[i] == name) return s.goal_values[i];
  }
  return NAN;
}

// iLQG with the short horizon of process_loss_test (it holds Stand with it and keeps up here);
// sampling with its defaults.
std::vector<std::string> Planner(const std::string& url, const std::string& name) {
  std::vector<std::string> argv = {BinPath("mpc_server"),
                                   "--lcm-url",
                                   url,
                                   "--planner",
                                   name,
                                   "--mode",
                                   "realtime",
                                   "--task",
                                   "stand",
                                   "--cost",
                                   "shaped",
                                   "--threads",
                                   "2"};
  if (name == "ilqg") argv.insert(argv.end(), {"--setting", "horizon=0.2"});
  return argv;
}

TEST(PlannerSwap, IlqgStoppedMidStandAndSamplingStartedTheEpisodeGoesOnUnderBoth) {
  const std::string dir = FreshDir("planner_swap");
  const std::string url = testing::TestBusUrl(7921);
  bus::Bus bus(url);
  double sim_time = -1;
  bool logger_up = false;
  bus.Subscribe<robot_state_t>(
      "HBMPC_STATE", "state",
      [&](const robot_state_t& s) {
        if (s.episode_id == 1) sim_time = s.time;
      },
      10000);
  bus.Subscribe<heartbeat_t>(
      "HBMPC_HEARTBEAT", "heartbeat",
      [&](const heartbeat_t& h) { logger_up |= h.process == "logger"; }, 1000);
  Process recorder({BinPath("logger"), "--lcm-url", url, "record", dir + "/run.lcmlog"},
                   dir + "/logger.log");
  ASSERT_TRUE(HandleUntil(
      bus, [&] { return logger_up; }, 10.0));
  Process sim({BinPath("sim_server"), "--lcm-url", url, "--clock", "realtime", "--realtime-rate",
               std::to_string(kRate), "--publish-every", "10", "--heartbeat-period", "0.1"},
              dir + "/sim_server.log");
  auto ilqg = std::make_unique<Process>(Planner(url, "ilqg"), dir + "/mpc_server_ilqg.log");
  Process manager(
      {BinPath("task_manager"), "--lcm-url", url, "--task", "stand", "--episode-seconds",
       std::to_string(kEpisodeSeconds), "--clock", "realtime", "--wait-for",
       "sim_server,mpc_server", "--cost-param", "goal.head_height=" + std::to_string(kHeadHeight),
       "--summary-json", dir + "/summary.json"},
      dir + "/task_manager.log");

  ASSERT_TRUE(HandleUntil(
      bus, [&] { return sim_time >= kSwapAt; }, 60.0))
      << Slurp(dir + "/task_manager.log");
  ilqg->Signal(SIGTERM);
  ASSERT_EQ(ilqg->Wait(5.0), std::optional<int>(0)) << Slurp(dir + "/mpc_server_ilqg.log");
  const double stopped_at = sim_time;
  Process sampling(Planner(url, "sampling"), dir + "/mpc_server_sampling.log");
  ASSERT_TRUE(HandleUntil(
      bus, [&] { return !manager.Running(); }, 90.0));
  ASSERT_EQ(manager.Wait(0.0), std::optional<int>(0)) << Slurp(dir + "/task_manager.log");
  std::ifstream summary_file(dir + "/summary.json");
  const nlohmann::json summary = nlohmann::json::parse(summary_file);
  EXPECT_EQ(sampling.Stop(), 0);
  EXPECT_EQ(sim.Stop(), 0);
  EXPECT_EQ(recorder.Stop(10.0), 0);

  // The episode went on to its end (a fall under the new planner would be a result, not a crash).
  const std::string ended = summary["terminated_by"];
  EXPECT_TRUE(ended == "time_limit" || ended == "fell") << summary.dump();
  if (ended == "fell") {
    EXPECT_GT(summary["fall_time"].get<double>(), stopped_at);
  }
  EXPECT_EQ(summary["planner"], "sampling");  // the last planner status came from it

  const logger::DecodedLog log = logger::LoadLog(dir + "/run.lcmlog", bus::Channels{});
  // Plans in log order: all iLQG ones, then all sampling ones.
  int64_t last_ilqg = -1, first_sampling = -1;
  double ilqg_valid_until = -1;                    // the last iLQG plan's last knot (sim time)
  std::map<int64_t, int64_t> sampling_plan_event;  // sampling plan seq → event index
  int ilqg_plans = 0, sampling_plans = 0;
  std::vector<const planner_status_t*> ilqg_status, sampling_status;
  std::map<int32_t, heartbeat_t> planner_heartbeats;  // by pid, the last one
  std::map<int64_t, int64_t> state_episode;           // state seq → its episode id
  for (const auto& e : log.events) {
    if (const auto* st = std::get_if<robot_state_t>(&e.message))
      state_episode[st->seq] = st->episode_id;
  }
  for (size_t i = 0; i < log.events.size(); ++i) {
    const auto& m = log.events[i].message;
    if (const auto* p = std::get_if<plan_t>(&m)) {
      if (p->planner == "ilqg") {
        ++ilqg_plans;
        last_ilqg = static_cast<int64_t>(i);
        ilqg_valid_until = std::max(ilqg_valid_until, p->knot_times.back());
        EXPECT_EQ(first_sampling, -1) << "an iLQG plan after a sampling one";
      } else if (p->planner == "sampling") {
        ++sampling_plans;
        if (first_sampling < 0) first_sampling = static_cast<int64_t>(i);
        sampling_plan_event.emplace(p->seq, static_cast<int64_t>(i));
      } else {
        ADD_FAILURE() << "a plan from planner '" << p->planner << "'";
      }
    }
    if (const auto* s = std::get_if<planner_status_t>(&m)) {
      // A realtime planner also plans on the idle sim's states before the RESET, with the
      // defaults: only plans for the episode's states count.
      const auto episode = state_episode.find(s->answers_state_seq);
      if (episode == state_episode.end() || episode->second != 1) continue;
      (s->planner == "ilqg" ? ilqg_status : sampling_status).push_back(s);
    }
    if (const auto* h = std::get_if<heartbeat_t>(&m)) {
      if (h->process == "mpc_server") planner_heartbeats[h->pid] = *h;
    }
  }
  ASSERT_GT(ilqg_plans, 5);
  ASSERT_GT(sampling_plans, 5);
  EXPECT_LT(last_ilqg, first_sampling);

  // The sim applied both: states under a plan before the first sampling plan existed (iLQG's),
  // and states under a sampling plan after every iLQG plan had run out.
  int under_ilqg = 0, under_sampling = 0;
  for (size_t i = 0; i < log.events.size(); ++i) {
    const auto* s = std::get_if<robot_state_t>(&log.events[i].message);
    if (!s || s->episode_id != 1 || s->control_source != robot_state_t::CONTROL_PLAN) continue;
    if (static_cast<int64_t>(i) < first_sampling) ++under_ilqg;
    const auto plan = sampling_plan_event.find(s->applied_plan_seq);
    if (s->time > ilqg_valid_until && plan != sampling_plan_event.end() &&
        plan->second < static_cast<int64_t>(i)) {
      ++under_sampling;
    }
  }
  EXPECT_GT(under_ilqg, 10);
  EXPECT_GT(under_sampling, 10);

  // Both planned with the task manager's cost parameter: iLQG from the RESET, sampling from the
  // re-announcement (its planner loop may have planned once or twice before it arrived).
  ASSERT_FALSE(ilqg_status.empty());
  ASSERT_FALSE(sampling_status.empty());
  for (const auto* s : ilqg_status) EXPECT_EQ(Goal(*s, "goal.head_height"), kHeadHeight);
  int sampling_with_default = 0;
  for (const auto* s : sampling_status)
    sampling_with_default += Goal(*s, "goal.head_height") != kHeadHeight;
  EXPECT_EQ(Goal(*sampling_status.back(), "goal.head_height"), kHeadHeight);
  EXPECT_LE(sampling_with_default, 2);
  const auto sampling_beat = planner_heartbeats.find(sampling.pid());
  ASSERT_NE(sampling_beat, planner_heartbeats.end());
  EXPECT_EQ(Counter(sampling_beat->second, "cost_parameters_set"), 1);
  EXPECT_EQ(Counter(sampling_beat->second, "episode_joined"), 1);

  std::cout << "swap at t = " << stopped_at << " s: " << ilqg_plans << " iLQG plans, "
            << sampling_plans << " sampling plans (" << sampling_with_default
            << " made before the cost parameter arrived); states under iLQG " << under_ilqg
            << ", under sampling " << under_sampling << "; " << ended << ", score "
            << summary["score"] << " over " << summary["env_steps"] << " steps\n";
  EXPECT_TRUE(NothingLeftBehind(dir));
}

}  // namespace
}  // namespace hbmpc
