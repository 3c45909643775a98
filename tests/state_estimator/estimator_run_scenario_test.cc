// `hbmpc run` on the estimate: the planner plans from state_estimator's estimates of the sim's
// noisy sensor messages, the task manager scores the truth, and lockstep stays deterministic —
// also when the noise model drops many messages (a dropped reading of a state awaiting its plan
// deadlocked the lockstep handshake before the sim kept those).

#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "tests/support/hbmpc_run.h"

namespace hbmpc {
namespace {

namespace fs = std::filesystem;
using testing::RunToEnd;
using testing::Slurp;

const std::string kStandOnEstimate =
    "task: stand\nprotocol: humanoidbench\nplanner: ilqg\ncost: shaped\nclock: lockstep\n"
    "episode_seconds: 1\nseed: 3\nstate_source: estimator\n"
    "sensor_noise: {drop_probability: 0.2}\n";

TEST(EstimatorRun, LockstepOnTheEstimateEndsAndRepeatsBitForBitWithDrops) {
  const fs::path root = testing::ScratchRoot("estimator_run_test");
  const fs::path a = root / "a", b = root / "b";
  ASSERT_EQ(RunToEnd(a, kStandOnEstimate), 0) << Slurp(a / "hbmpc.log");
  ASSERT_EQ(RunToEnd(b, kStandOnEstimate), 0) << Slurp(b / "hbmpc.log");
  const nlohmann::json sa = testing::ReadJson(a / "out/summary.json");
  const nlohmann::json sb = testing::ReadJson(b / "out/summary.json");
  EXPECT_EQ(sa["env_steps"], 50);  // the whole second, not a stalled handshake
  EXPECT_FALSE(sa["fell"].get<bool>());
  EXPECT_EQ(sa["state_source"], "estimator");
  EXPECT_EQ(sa["score"].dump(), sb["score"].dump());
  // A fifth of the sensor messages went missing, none of them one the sim waited on.
  const nlohmann::json sim = testing::ReadJson(a / "out/sim_summary.json");
  EXPECT_GT(sim["sensors_dropped"].get<int>(), 50);
  const nlohmann::json& error = sa["estimation_error"];
  EXPECT_GT(error["matched"].get<int>(), 45);
  EXPECT_LT(error["orientation_deg"]["rms"].get<double>(), 2.0);
  EXPECT_LT(error["base_height_m"]["rms"].get<double>(), 0.02);
  if (!::testing::Test::HasFailure()) fs::remove_all(root);
}

}  // namespace
}  // namespace hbmpc
