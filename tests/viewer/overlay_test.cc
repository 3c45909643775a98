// The overlay's text from the messages a viewer holds.

#include "viewer/overlay.h"

#include <gtest/gtest.h>

namespace hbmpc::viewer {
namespace {

TEST(Overlay, ShowsTaskTimeScoreRealtimeAndPlannerTime) {
  hbmpc_msgs::robot_state_t state{};
  state.time = 1.25;
  hbmpc_msgs::episode_status_t status{};
  status.task = "push";
  status.protocol = "humanoidbench";
  status.planner = "ilqg";
  status.cost = "shaped";
  status.score = 42.25;
  status.env_step = 62;
  status.num_env_steps = 500;
  status.phase = hbmpc_msgs::episode_status_t::PHASE_RUNNING;
  hbmpc_msgs::planner_status_t planner{};
  planner.iteration_ms = 12.34;
  const Overlay o = MakeOverlay({&state, &status, &planner, 0.5});
  EXPECT_EQ(o.titles, "task\nmethod\ntime\nscore\nepisode\nrealtime\nplanner");
  EXPECT_EQ(o.values,
            "push (humanoidbench)\nilqg/shaped\n1.25 s\n42.2 after 62/500 steps\nrunning\n0.50x\n"
            "12.3 ms/iteration");
}

TEST(Overlay, NamesThePlansPlannerWhenTheStatusNamesNone) {
  hbmpc_msgs::robot_state_t state{};
  hbmpc_msgs::episode_status_t status{};
  status.cost = "shaped";
  EXPECT_NE(MakeOverlay({&state, &status, nullptr, -1, "scripted"}).values.find("scripted/shaped"),
            std::string::npos);
  EXPECT_NE(MakeOverlay({&state, &status, nullptr, -1, ""}).values.find("?/shaped"),
            std::string::npos);
}

TEST(Overlay, SaysWhatIsNotKnownYet) {
  hbmpc_msgs::robot_state_t state{};
  const Overlay o = MakeOverlay({&state, nullptr, nullptr, -1});
  EXPECT_EQ(o.titles, "task\ntime\nrealtime\nplanner");
  EXPECT_EQ(o.values, "(no episode status yet)\n0.00 s\n-\n-");
}

TEST(Overlay, RealtimeFactorComesFromPublishWallClocks) {
  hbmpc_msgs::robot_state_t a{}, b{};
  a.time = 1.0;
  b.time = 1.5;
  a.publish_wall_utime = 1'000'000;
  b.publish_wall_utime = 2'000'000;
  EXPECT_DOUBLE_EQ(RealtimeFactor(a, b), 0.5);
  EXPECT_EQ(RealtimeFactor(b, a), -1);
  EXPECT_EQ(RealtimeFactor(a, a), -1);
}

}  // namespace
}  // namespace hbmpc::viewer
