// The estimation error of a run, from two short logs this test writes: the sim's true states on
// HBMPC_STATE and an estimator's on HBMPC_STATE_ESTIMATE, with errors chosen so that every figure
// is worked out by hand.

#include "logger/estimation_error.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include "hbmpc_msgs/episode_command_t.hpp"
#include "hbmpc_msgs/run_metadata_t.hpp"
#include "logger/report.h"
#include "model/model.h"
#include "sim_server/simulation.h"
#include "tests/logger/raw_event.h"

namespace hbmpc::logger {
namespace {

using hbmpc_msgs::robot_state_t;
using testing::Event;

constexpr double kDeg = M_PI / 180;

class EstimationErrorTest : public ::testing::Test {
 protected:
  EstimationErrorTest() : sim_(model::LoadModel(model::ResolveScene("stand"))) {
    sim_.Reset({.episode_id = 3, .seed = 1, .noise = 0});
  }
  ~EstimationErrorTest() override {
    for (const std::string& p : paths_) std::filesystem::remove(p);
  }
  // The sim's state at physics step `step`, its base at (1, 2, 0.98), level, with velocities
  // (0.5, 0, 0) and (0, 0, 0.1).
  robot_state_t Truth(int64_t step) {
    robot_state_t s{};
    sim_.FillState(&s);
    s.seq = step;
    s.physics_step = step;
    s.time = 0.002 * static_cast<double>(step);
    s.utime = 2000 * step;
    const double base[7] = {1, 2, 0.98, 1, 0, 0, 0};
    std::copy(base, base + 7, s.qpos.begin());
    std::fill(s.qvel.begin(), s.qvel.end(), 0.0);
    s.qvel[0] = 0.5;
    s.qvel[5] = 0.1;
    return s;
  }
  robot_state_t Estimate(const robot_state_t& truth) {
    robot_state_t s = truth;
    s.source = robot_state_t::SOURCE_ESTIMATE;
    return s;
  }
  DecodedLog Write(const std::vector<std::pair<std::string, robot_state_t>>& states) {
    std::vector<RawEvent> events;
    for (const auto& [channel, s] : states) {
      events.push_back(Event(channel, s, static_cast<int64_t>(events.size())));
    }
    const std::string path = (std::filesystem::temp_directory_path() /
                              ("estimation_error_test_" + std::to_string(getpid()) + "_" +
                               std::to_string(paths_.size()) + ".lcmlog"))
                                 .string();
    paths_.push_back(path);
    testing::WriteLcmLog(path, events);
    return LoadLog(path, bus::Channels{});
  }
  const mjModel* model() const { return sim_.model(); }

  sim_server::Simulation sim_;
  std::vector<std::string> paths_;
};

// Steps 10 and 20 matched; 30 untrusted, 40 without a truth; step 10's truth logged twice (a
// lockstep re-send) and an estimate-sourced state on the truth channel, both changing nothing.
TEST_F(EstimationErrorTest, FiguresAreTheRmsAndMaximumOverTheMatchedSteps) {
  const robot_state_t t10 = Truth(10), t20 = Truth(20), t30 = Truth(30);
  robot_state_t e10 = Estimate(t10);
  e10.qpos[0] += 0.03;  // position error (0.03, 0.04, 0): 0.05 m, height 0
  e10.qpos[1] += 0.04;
  e10.qpos[3] = std::cos(1 * kDeg);  // 2° about z (yaw)
  e10.qpos[6] = std::sin(1 * kDeg);
  e10.qvel[0] += 0.1;                              // 0.1 m/s
  e10.qvel[5] += 0.2;                              // 0.2 rad/s
  for (int j = 6; j < 25; ++j) e10.qvel[j] = 0.1;  // every one of the 19 joints 0.1 rad/s off
  robot_state_t e20 = Estimate(t20);
  e20.qpos[2] -= 0.02;                 // 0.02 m, all of it height
  e20.qpos[3] = std::cos(1.5 * kDeg);  // 3° about x (roll)
  e20.qpos[4] = std::sin(1.5 * kDeg);
  e20.qvel[1] += 0.3;  // (0, 0.3, 0.4): 0.5 m/s
  e20.qvel[2] += 0.4;
  robot_state_t e30 = Estimate(t30);
  e30.trusted = 0;
  e30.qpos[0] += 10;  // far off, but not measured
  robot_state_t e40 = Estimate(Truth(40));
  robot_state_t mislabelled = Estimate(t20);
  mislabelled.qpos[2] += 1;
  const DecodedLog log = Write({{"HBMPC_STATE", t10},
                                {"HBMPC_STATE_ESTIMATE", e10},
                                {"HBMPC_STATE", t10},
                                {"HBMPC_STATE", mislabelled},
                                {"HBMPC_STATE", t20},
                                {"HBMPC_STATE_ESTIMATE", e20},
                                {"HBMPC_STATE", t30},
                                {"HBMPC_STATE_ESTIMATE", e30},
                                {"HBMPC_STATE_ESTIMATE", e40}});
  const std::optional<EstimationError> e = EstimationErrorFromLog(log, model());
  ASSERT_TRUE(e.has_value());
  EXPECT_EQ(e->estimates, 4);
  EXPECT_EQ(e->untrusted, 1);
  EXPECT_EQ(e->unmatched, 1);
  EXPECT_EQ(e->matched, 2);
  constexpr double kTol = 1e-9;
  // sqrt((0.05² + 0.02²) / 2)
  EXPECT_NEAR(e->base_position_m.rms, std::sqrt((0.0025 + 0.0004) / 2), kTol);
  EXPECT_NEAR(e->base_position_m.max, 0.05, kTol);
  EXPECT_NEAR(e->base_height_m.rms, std::sqrt(0.0004 / 2), kTol);  // 0 and 0.02
  EXPECT_NEAR(e->base_height_m.max, 0.02, kTol);
  EXPECT_NEAR(e->orientation_deg.rms, std::sqrt((4.0 + 9.0) / 2), 1e-7);  // 2° and 3°
  EXPECT_NEAR(e->orientation_deg.max, 3, 1e-7);
  EXPECT_NEAR(e->base_linear_velocity_mps.rms, std::sqrt((0.01 + 0.25) / 2), kTol);
  EXPECT_NEAR(e->base_linear_velocity_mps.max, 0.5, kTol);
  EXPECT_NEAR(e->base_angular_velocity_radps.rms, std::sqrt(0.04 / 2), kTol);  // 0.2 and 0
  EXPECT_NEAR(e->base_angular_velocity_radps.max, 0.2, kTol);
  // 19 joints 0.1 off at one step, none at the other: sqrt(19 · 0.01 / 38).
  EXPECT_NEAR(e->joint_velocity_radps.rms, std::sqrt(0.005), kTol);
  EXPECT_NEAR(e->joint_velocity_radps.max, 0.1, kTol);

  const nlohmann::json json = ToJson(*e);
  EXPECT_EQ(json["matched"], 2);
  EXPECT_DOUBLE_EQ(json["base_height_m"]["max"].get<double>(), e->base_height_m.max);

  // The trace: both matched steps, truth and estimate side by side.
  const EstimationTrace trace = EstimationTraceFromLog(log, model());
  ASSERT_EQ(trace.time.size(), 2u);
  EXPECT_DOUBLE_EQ(trace.time[1], 0.04);
  EXPECT_DOUBLE_EQ(trace.height_true[1], 0.98);
  EXPECT_NEAR(trace.height_estimate[1], 0.96, kTol);
  EXPECT_DOUBLE_EQ(trace.vx_estimate[0], 0.6);
  EXPECT_NEAR(trace.roll_true[1], 0, kTol);
  EXPECT_NEAR(trace.roll_estimate[1], 3, 1e-7);
  EXPECT_NEAR(trace.pitch_estimate[0], 0, kTol);  // a yaw moves neither roll nor pitch
  EXPECT_NEAR(trace.roll_estimate[0], 0, kTol);
}

TEST_F(EstimationErrorTest, ALogWithoutEstimatesHasNoFiguresAndAnExactOneHasZeros) {
  const DecodedLog truth_only = Write({{"HBMPC_STATE", Truth(10)}, {"HBMPC_STATE", Truth(20)}});
  EXPECT_FALSE(EstimationErrorFromLog(truth_only, model()).has_value());
  EXPECT_TRUE(EstimationTraceFromLog(truth_only, model()).time.empty());
  const robot_state_t t = Truth(10);
  const DecodedLog exact = Write({{"HBMPC_STATE", t}, {"HBMPC_STATE_ESTIMATE", Estimate(t)}});
  const std::optional<EstimationError> e = EstimationErrorFromLog(exact, model());
  ASSERT_TRUE(e.has_value());
  EXPECT_EQ(e->matched, 1);
  EXPECT_EQ(e->base_position_m.max, 0);
  EXPECT_EQ(e->orientation_deg.max, 0);
  EXPECT_EQ(e->joint_velocity_radps.rms, 0);
}

// `logger report` on a recorded run with an estimator: the score is the truth's (estimates of a
// fallen robot beside it change nothing), and the estimation error is in the report.
TEST_F(EstimationErrorTest, TheReportScoresTheTruthAndGivesTheEstimationError) {
  hbmpc_msgs::run_metadata_t metadata{};
  metadata.config_yaml =
      "task: stand\nprotocol: paper\nepisode_seconds: 0.02\nstate_source: estimator\n";
  hbmpc_msgs::episode_command_t reset{};
  reset.command = hbmpc_msgs::episode_command_t::RESET;
  reset.episode_id = 3;
  reset.task = "stand";
  reset.cost = "shaped";
  reset.keyframe = "home";
  reset.seed = 1;
  reset.walk_speed = 1;  // as the task manager sends it, whatever the task
  hbmpc_msgs::episode_command_t start = reset;
  start.command = hbmpc_msgs::episode_command_t::START;
  std::vector<std::pair<std::string, robot_state_t>> truth_only, with_estimates;
  for (int step = 1; step <= 10; ++step) {
    sim_.Step();
    robot_state_t truth{};
    sim_.FillState(&truth);
    truth.seq = step;
    robot_state_t fallen = Estimate(truth);
    fallen.qpos[2] = 0.1;  // below the fall line: scored, it would end the episode
    truth_only.push_back({"HBMPC_STATE", truth});
    // The estimate first: it carries the truth's seq, so whichever comes first of the two would
    // be scored were the report not to tell them apart.
    with_estimates.push_back({"HBMPC_STATE_ESTIMATE", fallen});
    with_estimates.push_back({"HBMPC_STATE", truth});
  }
  auto report = [&](const std::vector<std::pair<std::string, robot_state_t>>& states) {
    std::vector<RawEvent> events = {Event("HBMPC_RUN_METADATA", metadata, 0),
                                    Event("HBMPC_EPISODE_COMMAND", reset, 1),
                                    Event("HBMPC_EPISODE_COMMAND", start, 2)};
    for (const auto& [channel, s] : states) {
      events.push_back(Event(channel, s, static_cast<int64_t>(events.size())));
    }
    const std::string path = (std::filesystem::temp_directory_path() /
                              ("estimation_report_test_" + std::to_string(getpid()) + "_" +
                               std::to_string(paths_.size()) + ".lcmlog"))
                                 .string();
    paths_.push_back(path);
    testing::WriteLcmLog(path, events);
    return ReportFromLog(LoadLog(path, bus::Channels{}));
  };
  const nlohmann::json truth = report(truth_only), both = report(with_estimates);
  EXPECT_EQ(both["env_steps"], 10);
  EXPECT_EQ(both["fell"], false);
  EXPECT_EQ(both["score"].dump(), truth["score"].dump());
  EXPECT_EQ(both["messages"]["state"], 10);
  EXPECT_EQ(both["state_source"], "estimator");
  EXPECT_FALSE(truth.contains("estimation_error"));
  ASSERT_TRUE(both.contains("estimation_error")) << both.dump(1);
  EXPECT_EQ(both["estimation_error"]["matched"], 10);
  // The robot stands at about its keyframe height throughout: every estimate is that less 0.1 m.
  const double last_height = truth_only.back().second.qpos[2];
  EXPECT_NEAR(both["estimation_error"]["base_height_m"]["max"].get<double>(), last_height - 0.1,
              0.01);
}

TEST(EstimationError, TheRobotsJointsAreItsTreesNotThePushBoxs) {
  const model::ModelPtr push = model::LoadModel(model::ResolveScene("push"));
  const RobotDofs dofs = FindRobotDofs(push.get());
  EXPECT_EQ(dofs.base_qpos, 0);
  EXPECT_EQ(dofs.base_dof, 0);
  ASSERT_EQ(dofs.joint_dofs.size(), 19u);  // the H1's actuated joints; the box's 6 dofs are not
  EXPECT_EQ(dofs.joint_dofs.front(), 6);
  EXPECT_EQ(dofs.joint_dofs.back(), 24);
}

}  // namespace
}  // namespace hbmpc::logger
