// The viewer's disturbance arrows (viewer/disturbance_arrows.h) on the Stand scene: where they
// start and end, and when they show.

#include "viewer/disturbance_arrows.h"

#include <gtest/gtest.h>

#include "model/model.h"

namespace hbmpc::viewer {
namespace {

using hbmpc_msgs::disturbance_t;

disturbance_t Push(double at, double duration, double fy) {
  disturbance_t m{};
  m.kind = disturbance_t::PUSH;
  m.source = "pushes";
  m.body = "pelvis";
  m.start_time = at;
  m.duration = duration;
  m.force[1] = fy;
  m.impulse = fy * duration;
  return m;
}

class DisturbanceArrowsTest : public ::testing::Test {
 protected:
  void SetUp() override {
    model_ = model::LoadModel(model::ResolveScene("stand"));
    data_ = model::MakeData(model_.get());
    mj_kinematics(model_.get(), data_.get());
    pelvis_ = mj_name2id(model_.get(), mjOBJ_BODY, "pelvis");
    ASSERT_GE(pelvis_, 0);
  }
  const double* Com() const { return data_->xipos + 3 * pelvis_; }

  model::ModelPtr model_;
  model::DataPtr data_;
  int pelvis_ = -1;
};

TEST_F(DisturbanceArrowsTest, APushIsAnArrowIntoTheBodyOneCentimetrePerNewtonWhileItActs) {
  const std::vector<disturbance_t> d = {Push(6.0, 0.1, 150.0)};
  const std::vector<Arrow> at = DisturbanceArrows(model_.get(), data_.get(), d, 6.05);
  ASSERT_EQ(at.size(), 1u);
  for (int k = 0; k < 3; ++k) EXPECT_EQ(at[0].to[k], Com()[k]);
  EXPECT_DOUBLE_EQ(at[0].from[0], Com()[0]);
  EXPECT_DOUBLE_EQ(at[0].from[1], Com()[1] - 1.5);  // 150 N along +y: drawn from 1.5 m at -y
  EXPECT_DOUBLE_EQ(at[0].from[2], Com()[2]);
  // From its first step to before the step after its last.
  EXPECT_EQ(DisturbanceArrows(model_.get(), data_.get(), d, 6.0).size(), 1u);
  EXPECT_TRUE(DisturbanceArrows(model_.get(), data_.get(), d, 5.998).empty());
  EXPECT_TRUE(DisturbanceArrows(model_.get(), data_.get(), d, 6.1).empty());
}

TEST_F(DisturbanceArrowsTest, AKickShowsAQuarterSecondAlongDeltaV) {
  disturbance_t kick{};
  kick.kind = disturbance_t::KICK;
  kick.source = "velocity_kicks";
  kick.body = "pelvis";
  kick.start_time = 15.0;
  kick.delta_v[0] = 1.0;
  const std::vector<disturbance_t> d = {kick};
  const std::vector<Arrow> at = DisturbanceArrows(model_.get(), data_.get(), d, 15.2);
  ASSERT_EQ(at.size(), 1u);
  EXPECT_DOUBLE_EQ(at[0].from[0], Com()[0] - 0.5);
  EXPECT_NE(at[0].rgba, Arrow{}.rgba) << "a kick is drawn in another colour than a push";
  EXPECT_TRUE(DisturbanceArrows(model_.get(), data_.get(), d, 15.25).empty());
}

TEST_F(DisturbanceArrowsTest, AnUnknownBodyOrNoForceDrawsNothing) {
  disturbance_t elsewhere = Push(1.0, 0.1, 100.0);
  elsewhere.body = "tail";
  const std::vector<disturbance_t> d = {elsewhere, Push(1.0, 0.1, 0.0)};
  EXPECT_TRUE(DisturbanceArrows(model_.get(), data_.get(), d, 1.05).empty());
}

}  // namespace
}  // namespace hbmpc::viewer
