#include "state/state_check.h"

#include <gtest/gtest.h>

#include <cmath>

#include "model/fingerprint.h"
#include "model/model.h"
#include "sim_server/simulation.h"

namespace hbmpc::state {
namespace {

class StateCheckTest : public ::testing::Test {
 protected:
  StateCheckTest() : sim_(model::LoadModel(model::ResolveScene("push"))) {
    sim_.Reset({.episode_id = 1, .seed = 1, .noise = 0.01});
    sim_.Step();
    sim_.FillState(&good_);
  }
  StateCheck Check(const hbmpc_msgs::robot_state_t& s) {
    return CheckState(s, sim_.model(), sim_.fingerprint());
  }
  sim_server::Simulation sim_;
  hbmpc_msgs::robot_state_t good_{};
};

TEST_F(StateCheckTest, AcceptsWhatTheSimPublishes) { EXPECT_TRUE(Check(good_).ok()); }

TEST_F(StateCheckTest, RejectsAnotherModel) {
  auto s = good_;
  s.model_fingerprint ^= 4;
  EXPECT_EQ(Check(s).rejection, StateRejection::kWrongModel);
  // A stand-scene state is not a push-scene state.
  sim_server::Simulation stand(model::LoadModel(model::ResolveScene("stand")));
  hbmpc_msgs::robot_state_t other{};
  stand.FillState(&other);
  EXPECT_EQ(Check(other).rejection, StateRejection::kWrongModel);
}

TEST_F(StateCheckTest, RejectsSizesThatDisagreeWithTheModelOrTheirCounts) {
  auto fewer = good_;
  fewer.nq -= 1;
  fewer.qpos.pop_back();
  EXPECT_EQ(Check(fewer).rejection, StateRejection::kWrongSize);
  auto inconsistent = good_;
  inconsistent.sensordata.pop_back();
  const StateCheck c = Check(inconsistent);
  EXPECT_EQ(c.rejection, StateRejection::kWrongSize);
  EXPECT_NE(c.detail.find("nsensordata"), std::string::npos) << c.detail;
  auto mocap = good_;
  mocap.mocap_quat[0].pop_back();
  EXPECT_EQ(Check(mocap).rejection, StateRejection::kWrongSize);
}

TEST_F(StateCheckTest, RejectsNonFiniteNumbersAnywhere) {
  for (auto field : {&hbmpc_msgs::robot_state_t::qpos, &hbmpc_msgs::robot_state_t::qvel,
                     &hbmpc_msgs::robot_state_t::ctrl, &hbmpc_msgs::robot_state_t::sensordata}) {
    auto s = good_;
    (s.*field)[3] = std::nan("");
    EXPECT_EQ(Check(s).rejection, StateRejection::kNonFinite);
    (s.*field)[3] = -INFINITY;
    EXPECT_EQ(Check(s).rejection, StateRejection::kNonFinite);
  }
  auto t = good_;
  t.time = INFINITY;
  EXPECT_EQ(Check(t).rejection, StateRejection::kNonFinite);
  auto m = good_;
  m.mocap_pos[0][1] = std::nan("");
  EXPECT_EQ(Check(m).rejection, StateRejection::kNonFinite);
}

TEST_F(StateCheckTest, TheSimsStateIsTrustedTruthWithoutUncertainty) {
  EXPECT_EQ(good_.source, +hbmpc_msgs::robot_state_t::SOURCE_SIM_TRUTH);
  EXPECT_EQ(good_.trusted, 1);
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(good_.base_position_std[i], 0);
    EXPECT_EQ(good_.base_orientation_std[i], 0);
    EXPECT_EQ(good_.base_linear_velocity_std[i], 0);
  }
}

TEST_F(StateCheckTest, AcceptsAnUntrustedEstimateWithItsUncertainty) {
  auto s = good_;
  s.source = hbmpc_msgs::robot_state_t::SOURCE_ESTIMATE;
  s.trusted = 0;  // a planner holds on it, but it is a valid message
  s.base_position_std[2] = 0.01;
  EXPECT_TRUE(Check(s).ok());
}

TEST_F(StateCheckTest, RejectsAnUnknownSourceAndBadUncertainties) {
  auto source = good_;
  source.source = 2;
  StateCheck c = Check(source);
  EXPECT_EQ(c.rejection, StateRejection::kBadValue);
  EXPECT_NE(c.detail.find("source 2"), std::string::npos) << c.detail;
  auto negative = good_;
  negative.base_orientation_std[1] = -0.1;
  c = Check(negative);
  EXPECT_EQ(c.rejection, StateRejection::kBadValue);
  EXPECT_NE(c.detail.find("base_orientation_std"), std::string::npos) << c.detail;
  auto nan = good_;
  nan.base_linear_velocity_std[0] = std::nan("");
  c = Check(nan);
  EXPECT_EQ(c.rejection, StateRejection::kNonFinite);
  EXPECT_NE(c.detail.find("base_linear_velocity_std"), std::string::npos) << c.detail;
  EXPECT_STREQ(RejectionName(StateRejection::kBadValue), "bad_value");
}

}  // namespace
}  // namespace hbmpc::state
