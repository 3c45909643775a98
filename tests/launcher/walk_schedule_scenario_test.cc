// A scheduled Walk goal change travels the real system: the task manager announces it at the first
// state at or past its time, scores from that state on against it, and every plan for a later state
// — none for an earlier one — is made for it. Lockstep, so "later" is exact; the log shows it all.

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>

#include "logger/decoded_log.h"
#include "tests/support/process.h"

namespace hbmpc {
namespace {

namespace fs = std::filesystem;
using hbmpc_msgs::episode_command_t;

std::string Slurp(const std::string& path) {
  std::ifstream in(path);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

double Goal(const hbmpc_msgs::planner_status_t& s, const std::string& name) {
  for (int i = 0; i < s.num_goals; ++i) {
    if (s.goal_names[i] == name) return s.goal_values[i];
  }
  ADD_FAILURE() << "planner status without " << name;
  return NAN;
}

TEST(WalkSchedule, PlansForEveryLaterStateAreMadeForTheNewGoal) {
  const fs::path dir =
      fs::temp_directory_path() / ("hbmpc_walk_schedule_" + std::to_string(getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  // A short horizon keeps iLQG cheap; the goal changes after 0.1 s of a 0.3 s episode.
  std::ofstream(dir / "walk.yaml")
      << "task: walk\nprotocol: extended\nepisode_seconds: 0.3\nplanner: ilqg\n"
         "planner_settings: {horizon: 0.1}\nthreads: 1\nclock: lockstep\n"
         "walk_schedule: '0:1:0,0.1:0.6:30'\n";
  testing::Process run({testing::BinPath("hbmpc"), "run", (dir / "walk.yaml").string(), "--out",
                        (dir / "out").string(), "--quiet"},
                       (dir / "hbmpc.log").string());
  ASSERT_EQ(run.Wait(300).value_or(-1), 0) << Slurp((dir / "hbmpc.log").string());

  const logger::DecodedLog log =
      logger::LoadLog((dir / "out/run.lcmlog").string(), bus::Channels{});
  std::map<int64_t, double> state_time;  // robot_state_t seq → sim time
  double goal_time = NAN;
  int set_targets = 0;
  std::vector<const hbmpc_msgs::planner_status_t*> statuses;
  std::vector<const hbmpc_msgs::episode_status_t*> episode;
  for (const auto& e : log.events) {
    if (const auto* s = std::get_if<hbmpc_msgs::robot_state_t>(&e.message))
      state_time[s->seq] = s->time;
    if (const auto* c = std::get_if<episode_command_t>(&e.message)) {
      if (c->command == episode_command_t::SET_TARGET) {
        ++set_targets;
        goal_time = c->goal_time;
        EXPECT_EQ(c->walk_speed, 0.6);
        EXPECT_NEAR(c->walk_direction, M_PI / 6, 1e-15);
        EXPECT_TRUE(std::isnan(c->target[0]));  // no marker to move
      }
    }
    if (const auto* p = std::get_if<hbmpc_msgs::planner_status_t>(&e.message))
      statuses.push_back(p);
    if (const auto* s = std::get_if<hbmpc_msgs::episode_status_t>(&e.message)) episode.push_back(s);
  }
  ASSERT_EQ(set_targets, 1);
  EXPECT_NEAR(goal_time, 0.1, 1e-9);

  int before = 0, after = 0;
  for (const auto* p : statuses) {
    ASSERT_TRUE(state_time.count(p->answers_state_seq));
    const double t = state_time[p->answers_state_seq];
    if (t > goal_time) {
      ++after;
      EXPECT_EQ(Goal(*p, "goal.speed"), 0.6) << "plan for t = " << t;
      EXPECT_NEAR(Goal(*p, "goal.direction"), 30.0, 1e-12) << "plan for t = " << t;
    } else {
      ++before;
      EXPECT_EQ(Goal(*p, "goal.speed"), 1.0) << "plan for t = " << t;
      EXPECT_EQ(Goal(*p, "goal.direction"), 0.0) << "plan for t = " << t;
    }
  }
  EXPECT_GE(before, 5);
  EXPECT_GE(after, 9);
  // The task manager scored from the state at 0.1 s on against the new goal.
  int scored_new = 0;
  for (const auto* s : episode) {
    if (s->env_step == 0) continue;
    const double t = 0.02 * static_cast<double>(s->env_step);
    EXPECT_EQ(s->walk_speed, t < 0.1 - 1e-9 ? 1.0 : 0.6) << "step " << s->env_step;
    scored_new += s->walk_speed == 0.6;
  }
  EXPECT_GE(scored_new, 10);

  const nlohmann::json summary = nlohmann::json::parse(Slurp((dir / "out/summary.json").string()));
  EXPECT_EQ(summary["env_steps"], 15);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace hbmpc
