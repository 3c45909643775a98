// The state_estimator process's per-message work without the bus: what it rejects and counts,
// when it starts over, and the state it publishes.

#include "state_estimator/estimator_node.h"

#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include <cmath>
#include <limits>

#include "model/fingerprint.h"
#include "model/model.h"
#include "tests/state_estimator/mujoco_sensors.h"

namespace hbmpc::state_estimator {
namespace {

using hbmpc_msgs::robot_sensors_t;
using hbmpc_msgs::robot_state_t;

// The sensors of a Stand episode holding the home pose, one message per physics step; every
// `state_every` steps the sim "published a state" (state_seq counts them).
class Episode {
 public:
  explicit Episode(const mjModel* m, int64_t episode_id = 7) : m_(m), d_(model::MakeData(m)) {
    mj_resetDataKeyframe(m, d_.get(), mj_name2id(m, mjOBJ_KEY, "home"));
    layout_ = MakeRobotLayout(m);
    episode_id_ = episode_id;
  }
  robot_sensors_t Next(bool awaiting = false) {
    SensorReading r;
    if (step_ == 0) {
      r = testing::Now(m_, d_.get(), layout_);
    } else {
      mju_copy(d_->ctrl, m_->key_ctrl, m_->nu);
      r = testing::Step(m_, d_.get(), layout_);
    }
    const robot_sensors_t msg = testing::ToMessage(m_, d_.get(), layout_, r, episode_id_, step_,
                                                   step_ % 10 == 0 ? step_ / 10 : -1, awaiting);
    ++step_;
    return msg;
  }
  const mjData* data() const { return d_.get(); }

 private:
  const mjModel* m_;
  model::DataPtr d_;
  RobotLayout layout_;
  int64_t episode_id_ = 0;
  int64_t step_ = 0;
};

class EstimatorNodeTest : public ::testing::Test {
 protected:
  model::ModelPtr m_ = model::LoadModel(model::AssetsDir() + "/scenes/stand.xml");
  bus::Counters counters_;
  EstimatorNode node_{m_.get(), NodeConfig{}, &counters_};
};

TEST_F(EstimatorNodeTest, PublishesTheSimsStateSeqAndHandshakeOnly) {
  Episode episode(m_.get());
  const hbmpc_msgs::robot_state_t* s = node_.Process(episode.Next(/*awaiting=*/true));
  ASSERT_NE(s, nullptr);  // step 0: state 0
  EXPECT_EQ(s->seq, 0);
  EXPECT_TRUE(s->awaiting_plan);
  EXPECT_EQ(s->episode_id, 7);
  EXPECT_EQ(counters_.Get("estimator_reinitialised_start"), 1);
  for (int i = 1; i < 10; ++i) EXPECT_EQ(node_.Process(episode.Next()), nullptr) << i;
  s = node_.Process(episode.Next(true));
  ASSERT_NE(s, nullptr);
  EXPECT_EQ(s->seq, 1);
  EXPECT_EQ(s->physics_step, 10);
  EXPECT_EQ(s->utime, 20000);
  EXPECT_DOUBLE_EQ(s->time, 0.02);
  EXPECT_EQ(s->nq, m_->nq);
  EXPECT_EQ(s->nsensordata, m_->nsensordata);
  // sensordata is of the estimate: pelvis_pos reads the estimated base position.
  const int pelvis_pos = mj_name2id(m_.get(), mjOBJ_SENSOR, "pelvis_pos");
  const int adr = m_->sensor_adr[pelvis_pos];
  for (int k = 0; k < 3; ++k) EXPECT_DOUBLE_EQ(s->sensordata[adr + k], s->qpos[k]);
  // The joints are the encoders', exactly.
  for (int k = 7; k < m_->nq; ++k) EXPECT_EQ(s->qpos[k], episode.data()->qpos[k]);
  EXPECT_NEAR(s->qpos[2], episode.data()->qpos[2], 3e-3);
  EXPECT_EQ(counters_.Get("estimates_published"), 2);
}

TEST_F(EstimatorNodeTest, RejectsAndCountsBadMessages) {
  Episode episode(m_.get());
  robot_sensors_t good = episode.Next();
  robot_sensors_t wrong_model = good, wrong_size = good, nan = good, bad_quat = good;
  wrong_model.model_fingerprint ^= 1;
  wrong_size.num_joints = 18;
  wrong_size.joint_pos.pop_back();
  wrong_size.joint_vel.pop_back();
  nan.gyro[1] = std::numeric_limits<double>::quiet_NaN();
  bad_quat.orientation[0] = 2;
  EXPECT_EQ(node_.Process(wrong_model), nullptr);
  EXPECT_EQ(node_.Process(wrong_size), nullptr);
  EXPECT_EQ(node_.Process(nan), nullptr);
  EXPECT_EQ(node_.Process(bad_quat), nullptr);
  EXPECT_EQ(counters_.Get("sensors_rejected_wrong_model"), 1);
  EXPECT_EQ(counters_.Get("sensors_rejected_wrong_size"), 1);
  EXPECT_EQ(counters_.Get("sensors_rejected_non_finite"), 1);
  EXPECT_EQ(counters_.Get("sensors_rejected_bad_value"), 1);
  EXPECT_NE(node_.last_rejection_detail().find("unit quaternion"), std::string::npos);
  EXPECT_FALSE(node_.initialized());  // nothing bad reached the filter
  EXPECT_NE(node_.Process(good), nullptr);
  const robot_sensors_t next = episode.Next();
  EXPECT_EQ(node_.Process(next), nullptr);  // step 1: the sim published no state
  EXPECT_EQ(node_.Process(good), nullptr);  // step 0 again, late
  EXPECT_EQ(counters_.Get("sensors_rejected_stale"), 1);
}

TEST_F(EstimatorNodeTest, TheSameStepAgainIsAnsweredUnderItsNewStateSeq) {
  // After a reset the sim publishes the reset state, then the same step as the state it waits
  // on, and again each heartbeat period until a plan answers: each must reach the planner.
  Episode episode(m_.get());
  robot_sensors_t reset = episode.Next();
  reset.awaiting_plan = false;
  const hbmpc_msgs::robot_state_t* first = node_.Process(reset);
  ASSERT_NE(first, nullptr);
  const std::vector<double> qpos = first->qpos;
  robot_sensors_t awaited = reset;
  awaited.state_seq = 1;
  awaited.awaiting_plan = true;
  const hbmpc_msgs::robot_state_t* again = node_.Process(awaited);
  ASSERT_NE(again, nullptr);
  EXPECT_EQ(again->seq, 1);
  EXPECT_TRUE(again->awaiting_plan);
  EXPECT_EQ(again->qpos, qpos);  // the filter ran once for the step
  awaited.state_seq = -1;
  EXPECT_EQ(node_.Process(awaited), nullptr);
  EXPECT_EQ(counters_.Get("sensors_repeated"), 2);
  EXPECT_EQ(counters_.Get("sensors_rejected_stale"), 0);
  EXPECT_EQ(counters_.Get("estimator_reinitialised"), 1);
}

TEST_F(EstimatorNodeTest, StartsOverOnANewEpisodeAndAfterAGap) {
  Episode first(m_.get(), 1);
  for (int i = 0; i < 5; ++i) node_.Process(first.Next());
  EXPECT_EQ(counters_.Get("estimator_reinitialised"), 1);
  // physics_step 4 -> 29 (24 messages lost, a step of 25) is integrated over; 29 -> 55 starts over.
  for (int i = 0; i < 24; ++i) first.Next();
  node_.Process(first.Next());
  EXPECT_EQ(counters_.Get("estimator_reinitialised"), 1);
  for (int i = 0; i < 25; ++i) first.Next();
  node_.Process(first.Next());
  EXPECT_EQ(counters_.Get("estimator_reinitialised_gap"), 1);
  Episode second(m_.get(), 2);
  node_.Process(second.Next());
  EXPECT_EQ(counters_.Get("estimator_reinitialised_new_episode"), 1);
  EXPECT_EQ(counters_.Get("estimator_reinitialised"), 3);
}

TEST_F(EstimatorNodeTest, AStartMidEpisodeIsUntrustedForTheWarmUp) {
  // From physics step 0 (the reset state, at rest) an estimate is trusted at once.
  Episode first(m_.get(), 1);
  const robot_state_t* s = node_.Process(first.Next());
  ASSERT_NE(s, nullptr);
  EXPECT_TRUE(s->trusted);
  EXPECT_EQ(static_cast<int>(s->source), static_cast<int>(robot_state_t::SOURCE_ESTIMATE));
  EXPECT_GT(s->base_position_std[2], 0.0);
  // A restarted estimator joins at step 100: its states (every 10th step) are untrusted until
  // step 100 + 125 and trusted from the first state at or after it (step 230).
  EstimatorNode restarted(m_.get(), NodeConfig{}, &counters_);
  for (int i = 1; i < 100; ++i) first.Next();
  int untrusted = 0;
  for (int step = 100; step <= 240; ++step) {
    s = restarted.Process(first.Next());
    if (s == nullptr) continue;
    if (step < 225) {
      EXPECT_FALSE(s->trusted) << "step " << step;
      ++untrusted;
    } else {
      EXPECT_TRUE(s->trusted) << "step " << step;
    }
  }
  EXPECT_EQ(untrusted, 13);  // steps 100, 110, ..., 220
  EXPECT_EQ(counters_.Get("estimates_untrusted"), 13);
}

TEST_F(EstimatorNodeTest, TheSameMessagesGiveTheSameStatesBitForBit) {
  bus::Counters other_counters;
  EstimatorNode other(m_.get(), NodeConfig{}, &other_counters);
  Episode episode(m_.get());
  for (int i = 0; i < 300; ++i) {
    const robot_sensors_t msg = episode.Next();
    const hbmpc_msgs::robot_state_t* a = node_.Process(msg);
    const hbmpc_msgs::robot_state_t* b = other.Process(msg);
    ASSERT_EQ(a == nullptr, b == nullptr);
    if (!a) continue;
    EXPECT_EQ(a->qpos, b->qpos);
    EXPECT_EQ(a->qvel, b->qvel);
    EXPECT_EQ(a->sensordata, b->sensordata);
  }
}

}  // namespace
}  // namespace hbmpc::state_estimator
