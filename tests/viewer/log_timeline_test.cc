// The log viewer's timeline draws the sim's states: an estimator's estimates logged beside them
// (HBMPC_STATE_ESTIMATE, the same physics steps) are not the robot as it was.

#include "viewer/log_timeline.h"

#include <gtest/gtest.h>

#include "tests/logger/raw_event.h"

namespace hbmpc::viewer {
namespace {

using hbmpc_msgs::robot_state_t;

robot_state_t State(int64_t step, double height, int8_t source) {
  robot_state_t s{};
  s.seq = step;
  s.episode_id = 1;
  s.physics_step = step;
  s.time = 0.002 * static_cast<double>(step);
  s.source = source;
  s.trusted = 1;
  s.nq = 3;
  s.qpos = {0, 0, height};
  return s;
}

TEST(LogTimeline, DrawsTheSimsStatesNotTheEstimatesBesideThem) {
  std::vector<logger::RawEvent> raw;
  for (int64_t step = 0; step < 3; ++step) {
    // The estimate first: of two states at one physics step the timeline would keep the first.
    raw.push_back(logger::testing::Event("HBMPC_STATE_ESTIMATE",
                                         State(step, 0.5, robot_state_t::SOURCE_ESTIMATE),
                                         static_cast<int64_t>(raw.size())));
    raw.push_back(logger::testing::Event("HBMPC_STATE",
                                         State(step, 0.98, robot_state_t::SOURCE_SIM_TRUTH),
                                         static_cast<int64_t>(raw.size())));
  }
  const LogTimeline timeline(logger::DecodeEvents(std::move(raw), bus::Channels{}), "test");
  EXPECT_EQ(timeline.num_states(), 3u);
  for (double t : {0.0, 0.002, 0.004}) {
    const Moment m = timeline.At(t);
    ASSERT_NE(m.state, nullptr);
    EXPECT_EQ(m.state->source, +robot_state_t::SOURCE_SIM_TRUTH) << t;
    EXPECT_EQ(m.state->qpos[2], 0.98) << t;
  }
}

}  // namespace
}  // namespace hbmpc::viewer
