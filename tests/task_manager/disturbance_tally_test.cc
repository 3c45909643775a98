// summary.json's "disturbances" (task_manager/disturbance_tally.h) on hand-worked times, the
// report's accounting of repeated messages, and the checkpoint that carries them over a restart.

#include "task_manager/disturbance_tally.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <vector>

#include "hbmpc_msgs/disturbance_t.hpp"
#include "task_manager/checkpoint.h"
#include "task_manager/report.h"

namespace hbmpc::task_manager {
namespace {

using hbmpc_msgs::disturbance_t;

DisturbanceRecord Push(int index, double at, double impulse) {
  return {.kind = disturbance_t::PUSH,
          .source = "pushes",
          .source_index = index,
          .start_time = at,
          .impulse = impulse};
}

DisturbanceRecord Kick(int index, double at, double impulse) {
  return {.kind = disturbance_t::KICK,
          .source = "velocity_kicks",
          .source_index = index,
          .start_time = at,
          .impulse = impulse};
}

TEST(DisturbanceTally, NoneIsAllZerosEvenWithAFall) {
  const std::vector<double> falls = {1.0};
  const DisturbanceTotals t = TallyDisturbances({}, falls);
  EXPECT_EQ(t.applied, 0);
  EXPECT_EQ(t.falls_within_3s, 0);
  EXPECT_EQ(t.largest_impulse, 0.0);
  EXPECT_EQ(t.largest_impulse_survived, 0.0);
}

TEST(DisturbanceTally, CountsKindsAndTheLargestImpulseWithoutAFall) {
  const std::vector<DisturbanceRecord> d = {Push(0, 0.5, 5.0), Kick(0, 1.2, 3.0),
                                            Push(1, 1.5, 4.0)};
  const DisturbanceTotals t = TallyDisturbances(d, {});
  EXPECT_EQ(t.applied, 3);
  EXPECT_EQ(t.pushes, 2);
  EXPECT_EQ(t.kicks, 1);
  EXPECT_EQ(t.largest_impulse, 5.0);
  EXPECT_EQ(t.falls_within_3s, 0);
  EXPECT_EQ(t.largest_impulse_survived, 5.0);
}

TEST(DisturbanceTally, AFallWithinThreeSecondsCountsAndItsPushIsNotSurvived) {
  // 60 N s at 0.5 s, down at 1.4 s: 0.9 s after it.
  const std::vector<DisturbanceRecord> d = {Push(0, 0.5, 60.0)};
  const std::vector<double> falls = {1.4};
  const DisturbanceTotals t = TallyDisturbances(d, falls);
  EXPECT_EQ(t.falls_within_3s, 1);
  EXPECT_EQ(t.largest_impulse, 60.0);
  EXPECT_EQ(t.largest_impulse_survived, 0.0);
}

TEST(DisturbanceTally, TheWindowIsClosedAtBothEnds) {
  // A fall at the push's very start, and one exactly 3 s after another's.
  const std::vector<DisturbanceRecord> at_start = {Push(0, 2.0, 7.0)};
  const std::vector<double> fall_at_start = {2.0};
  EXPECT_EQ(TallyDisturbances(at_start, fall_at_start).falls_within_3s, 1);

  // 10 N s at 1 s survived (the fall at 8 s is 7 s later), 60 N s at 5 s did not (8 = 5 + 3).
  const std::vector<DisturbanceRecord> d = {Push(0, 1.0, 10.0), Push(1, 5.0, 60.0)};
  const std::vector<double> falls = {8.0};
  const DisturbanceTotals t = TallyDisturbances(d, falls);
  EXPECT_EQ(t.falls_within_3s, 1);
  EXPECT_EQ(t.largest_impulse_survived, 10.0);

  // 1 ms later than 3 s: the fall is not the push's.
  const std::vector<double> later = {8.001};
  const DisturbanceTotals u = TallyDisturbances(d, later);
  EXPECT_EQ(u.falls_within_3s, 0);
  EXPECT_EQ(u.largest_impulse_survived, 60.0);
}

TEST(DisturbanceTally, ADisturbanceAfterTheFallSurvivedNothing) {
  // Push keeps going after a fall: 40 N s at 2.5 s hit a robot down since 2.0 s.
  const std::vector<DisturbanceRecord> d = {Push(0, 1.0, 5.0), Push(1, 2.5, 40.0)};
  const std::vector<double> falls = {2.0};
  const DisturbanceTotals t = TallyDisturbances(d, falls);
  EXPECT_EQ(t.falls_within_3s, 1);  // the fall is 1 s after the first push
  EXPECT_EQ(t.largest_impulse, 40.0);
  EXPECT_EQ(t.largest_impulse_survived, 0.0);
}

TEST(DisturbanceTally, JsonHasTheKeysTheRobustnessReportReads) {
  const std::vector<DisturbanceRecord> d = {Push(0, 0.5, 5.0), Kick(0, 1.0, 2.5)};
  const nlohmann::json j = TotalsToJson(TallyDisturbances(d, {}));
  EXPECT_EQ(j, (nlohmann::json{{"applied", 2},
                               {"pushes", 1},
                               {"kicks", 1},
                               {"largest_impulse", 5.0},
                               {"falls_within_3s", 0},
                               {"largest_impulse_survived", 5.0}}));
}

disturbance_t Message(const std::string& source, int index, double at, double impulse) {
  disturbance_t m{};
  m.kind = disturbance_t::PUSH;
  m.source = source;
  m.source_index = index;
  m.body = "pelvis";
  m.start_time = at;
  m.duration = 0.1;
  m.force[1] = impulse / 0.1;
  m.impulse = impulse;
  return m;
}

TEST(DisturbanceTally, TheReportIgnoresARepeatedMessage) {
  TaskManagerReport r;
  r.AddDisturbance(Message("random_pushes", 0, 4.5, 20.0));
  r.AddDisturbance(Message("random_pushes", 0, 4.5, 20.0));  // a duplicated datagram
  r.AddDisturbance(Message("pushes", 0, 6.0, 15.0));         // same index, another source
  ASSERT_EQ(r.disturbances.size(), 2u);
  EXPECT_EQ(r.messages.at("disturbance"), 2);
  EXPECT_EQ(r.disturbances[1].source, "pushes");
  EXPECT_EQ(r.disturbances[1].start_time, 6.0);
}

TEST(DisturbanceTally, TheCheckpointCarriesTheDisturbances) {
  const std::string path = (std::filesystem::temp_directory_path() /
                            ("hbmpc_tally_checkpoint_" + std::to_string(getpid()) + ".json"))
                               .string();
  TaskManagerConfig config;
  Checkpoint c = CheckpointOf(config);
  c.report.AddDisturbance(Message("random_pushes", 3, 17.25, 20.0));
  WriteCheckpoint(path, c);
  const std::optional<Checkpoint> read = ReadCheckpoint(path);
  std::filesystem::remove(path);
  ASSERT_TRUE(read.has_value());
  ASSERT_EQ(read->report.disturbances.size(), 1u);
  const DisturbanceRecord& d = read->report.disturbances[0];
  EXPECT_EQ(d.kind, int8_t{disturbance_t::PUSH});
  EXPECT_EQ(d.source, "random_pushes");
  EXPECT_EQ(d.source_index, 3);
  EXPECT_EQ(d.start_time, 17.25);
  EXPECT_EQ(d.impulse, 20.0);
}

}  // namespace
}  // namespace hbmpc::task_manager
