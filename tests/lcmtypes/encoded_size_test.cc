// Encoded sizes of the hot-path messages for the H1 (quoted in lcmtypes/README.md), against sizes
// worked out by hand from the .lcm layouts.

#include <gtest/gtest.h>

#include <cstdio>

#include "hbmpc_msgs/plan_t.hpp"
#include "hbmpc_msgs/robot_state_t.hpp"

namespace hbmpc::wire {
namespace {

hbmpc_msgs::robot_state_t State(int nq, int nv, int nu, int nmocap, int nsensordata) {
  hbmpc_msgs::robot_state_t m{};
  m.nq = nq;
  m.qpos.assign(static_cast<size_t>(nq), 0.0);
  m.nv = nv;
  m.qvel.assign(static_cast<size_t>(nv), 0.0);
  m.na = 0;
  m.nu = nu;
  m.ctrl.assign(static_cast<size_t>(nu), 0.0);
  m.nmocap = nmocap;
  m.mocap_pos.assign(static_cast<size_t>(nmocap), std::vector<double>(3, 0.0));
  m.mocap_quat.assign(static_cast<size_t>(nmocap), std::vector<double>(4, 0.0));
  m.nsensordata = nsensordata;
  m.sensordata.assign(static_cast<size_t>(nsensordata), 0.0);
  return m;
}

hbmpc_msgs::plan_t Plan(int knots, int nu, int feedback_knots, int nq, int nv) {
  hbmpc_msgs::plan_t m{};
  m.planner = "ilqg";
  m.num_knots = knots;
  m.knot_times.assign(static_cast<size_t>(knots), 0.0);
  m.nu = nu;
  m.actions.assign(static_cast<size_t>(knots), std::vector<double>(static_cast<size_t>(nu), 0.0));
  m.num_feedback_knots = feedback_knots;
  m.nq = nq;
  m.nv = nv;
  m.na = 0;
  m.ndx = 2 * nv;
  m.qpos_ref.assign(static_cast<size_t>(feedback_knots),
                    std::vector<double>(static_cast<size_t>(nq)));
  m.qvel_ref.assign(static_cast<size_t>(feedback_knots),
                    std::vector<double>(static_cast<size_t>(nv)));
  m.act_ref.assign(static_cast<size_t>(feedback_knots), std::vector<double>());
  m.gains.assign(static_cast<size_t>(feedback_knots),
                 std::vector<std::vector<float>>(static_cast<size_t>(nu),
                                                 std::vector<float>(static_cast<size_t>(m.ndx))));
  return m;
}

// Fixed part: hash 8, six int64 48, time 8, two booleans and an int8 3, applied_plan_seq 8, six
// int32 counts 24: 99 bytes; then 8 bytes per double.
TEST(EncodedSize, RobotStateStand) {
  const auto m = State(26, 25, 19, 0, 78);
  EXPECT_EQ(m.getEncodedSize(), 99 + 8 * (26 + 25 + 19 + 78));  // 1283
  std::printf("robot_state_t stand: %d bytes\n", m.getEncodedSize());
}

TEST(EncodedSize, RobotStatePush) {
  const auto m = State(33, 31, 19, 1, 78);
  EXPECT_EQ(m.getEncodedSize(), 99 + 8 * (33 + 31 + 19 + 7 + 78));  // 1443
  std::printf("robot_state_t push: %d bytes\n", m.getEncodedSize());
}

// Fixed part: hash 8, five int64 40, planner "ilqg" 4 + 5, int8 1, seven int32 28: 86 bytes; knots
// 8 each, actions 8 x nu per knot, per feedback knot 8 x (nq + nv + na) and 4 x nu x ndx.
TEST(EncodedSize, PlanFeedforward) {
  const auto m = Plan(24, 19, 0, 26, 25);
  EXPECT_EQ(m.getEncodedSize(), 86 + 8 * 24 + 8 * 24 * 19);  // 3926
  std::printf("plan_t 24 knots, no feedback: %d bytes\n", m.getEncodedSize());
}

TEST(EncodedSize, PlanWithThreeFeedbackKnots) {
  const auto m = Plan(24, 19, 3, 26, 25);
  EXPECT_EQ(m.getEncodedSize(), 86 + 8 * 24 + 8 * 24 * 19 + 3 * (8 * (26 + 25) + 4 * 19 * 50));
  std::printf("plan_t 24 knots, 3 feedback knots: %d bytes\n", m.getEncodedSize());
}

}  // namespace
}  // namespace hbmpc::wire
