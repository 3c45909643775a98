// Issue 19, part 2: disturbances through `hbmpc run` with every process real (lockstep iLQG
// Stand). A scheduled push and a velocity kick: the log holds exactly the disturbance_t messages
// the library's Schedule gives for the episode's seed, summary.json counts them, the logger's
// report counts the same, a rerun is the same bit for bit and so is `logger resim`. A 500 N push
// for 0.2 s knocks Stand over within 3 s of it.

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <system_error>
#include <vector>

#include "disturbances/message.h"
#include "disturbances/schedule.h"
#include "disturbances/spec_json.h"
#include "logger/decoded_log.h"
#include "logger/report.h"
#include "model/model.h"
#include "tests/support/hbmpc_run.h"
#include "tests/support/process.h"

namespace hbmpc {
namespace {

namespace fs = std::filesystem;
using hbmpc_msgs::disturbance_t;
using testing::RunToEnd;
using testing::Slurp;

const fs::path& Root() {
  static const fs::path root = testing::ScratchRoot("disturbance_test");
  return root;
}

std::vector<disturbance_t> LoggedDisturbances(const logger::DecodedLog& log) {
  std::vector<disturbance_t> out;
  for (const auto& e : log.events) {
    if (const auto* d = std::get_if<disturbance_t>(&e.message)) out.push_back(*d);
  }
  return out;
}

constexpr char kStand[] =
    "task: stand\nplanner: ilqg\ncost: shaped\nclock: lockstep\nseed: 0\nepisode_seconds: 2\n";
// 5 N s sideways at 0.5 s (physics step 250, 50 steps), and kicks of up to 0.1 m/s every 1.2 s
// (one in the episode, at step 600).
constexpr char kSmall[] =
    "pushes: [{at: 0.5, body: pelvis, force: [0, 50, 0], duration: 0.1}]\n"
    "velocity_kicks: {every: [1.2, 1.2], max_dv_xy: 0.1}\n";

TEST(DisturbanceScenario, ScheduledPushAndKickArePublishedCountedAndDeterministic) {
  std::vector<nlohmann::json> summaries;
  for (const char* name : {"small_a", "small_b"}) {
    const fs::path dir = Root() / name;
    ASSERT_EQ(RunToEnd(dir, std::string(kStand) + kSmall), 0) << Slurp(dir / "hbmpc.log");
    summaries.push_back(testing::ReadJson(dir / "out/summary.json"));
  }
  const nlohmann::json& a = summaries[0];
  std::printf("Stand 2 s with a 5 N s push and a kick: score %.9f\n", a["score"].get<double>());
  EXPECT_EQ(a["env_steps"], 100);
  EXPECT_FALSE(a["fell"].get<bool>());
  // Lockstep with disturbances is as deterministic as without.
  EXPECT_EQ(summaries[1]["score"].dump(), a["score"].dump());
  EXPECT_EQ(summaries[1]["rewards"], a["rewards"]);

  // What the library schedules for the episode's seed (the scenario's) on the Stand scene.
  const model::ModelPtr stand = model::LoadModel(model::ResolveScene("stand"));
  const disturbances::DisturbanceSpec spec = disturbances::DisturbanceSpecFromJson(
      {{"pushes", {{{"at", 0.5}, {"body", "pelvis"}, {"force", {0, 50, 0}}, {"duration", 0.1}}}},
       {"velocity_kicks", {{"every", {1.2, 1.2}}, {"max_dv_xy", 0.1}}}});
  const disturbances::Schedule schedule(spec, 0, stand.get());
  const std::vector<disturbances::Disturbance> expected = schedule.StartingBetween(0, 999);
  ASSERT_EQ(expected.size(), 2u);
  EXPECT_EQ(expected[0].start_step, 250);
  EXPECT_EQ(expected[1].start_step, 600);

  const fs::path out = Root() / "small_a" / "out";
  const logger::DecodedLog log = logger::LoadLog((out / "run.lcmlog").string(), bus::Channels{});
  const std::vector<disturbance_t> logged = LoggedDisturbances(log);
  ASSERT_EQ(logged.size(), expected.size());
  for (size_t i = 0; i < logged.size(); ++i) {
    SCOPED_TRACE(i);
    const disturbance_t want = disturbances::ToMessage(expected[i], logged[i].seq, 1);
    const disturbance_t& got = logged[i];
    EXPECT_EQ(got.seq, static_cast<int64_t>(i));
    EXPECT_EQ(got.episode_id, a["episode_id"].get<int64_t>());
    EXPECT_EQ(got.physics_step, want.physics_step);
    EXPECT_EQ(got.utime, want.utime);
    EXPECT_EQ(got.kind, want.kind);
    EXPECT_EQ(got.source, want.source);
    EXPECT_EQ(got.source_index, want.source_index);
    EXPECT_EQ(got.body, "pelvis");
    EXPECT_EQ(got.start_time, want.start_time);
    EXPECT_EQ(got.duration, want.duration);
    for (int k = 0; k < 3; ++k) {
      EXPECT_EQ(got.force[k], want.force[k]);
      EXPECT_EQ(got.delta_v[k], want.delta_v[k]);
    }
    EXPECT_EQ(got.impulse, want.impulse);
    EXPECT_EQ(disturbances::CheckMessage(got), "");
  }
  // The push: 50 N for 50 steps of 2 ms, 5 N s; the kick: no force, 0 s.
  EXPECT_EQ(logged[0].kind, int8_t{disturbance_t::PUSH});
  EXPECT_EQ(logged[0].force[1], 50.0);
  EXPECT_DOUBLE_EQ(logged[0].impulse, 5.0);
  EXPECT_EQ(logged[0].duration, 0.1);
  EXPECT_EQ(logged[1].kind, int8_t{disturbance_t::KICK});
  EXPECT_EQ(logged[1].duration, 0.0);
  EXPECT_GT(logged[1].impulse, 0.0);

  const double largest = std::max(logged[0].impulse, logged[1].impulse);
  const nlohmann::json totals = {{"applied", 2},         {"pushes", 1},
                                 {"kicks", 1},           {"largest_impulse", largest},
                                 {"falls_within_3s", 0}, {"largest_impulse_survived", largest}};
  EXPECT_EQ(a["disturbances"], totals) << a["disturbances"].dump();
  EXPECT_EQ(a["messages"]["disturbance"], 2);
  // The logger's report from the log alone counts the same.
  EXPECT_EQ(logger::ReportFromLog(log)["disturbances"], totals);

  const nlohmann::json sim = testing::ReadJson(out / "sim_summary.json");
  EXPECT_EQ(sim["disturbances"], disturbances::Describe(spec));
  ASSERT_EQ(sim["disturbances_applied"].size(), 2u) << sim.dump();
  EXPECT_EQ(sim["disturbances_applied"][0]["physics_step"], 250);
  EXPECT_EQ(sim["disturbances_applied"][1]["kind"], "kick");
  EXPECT_EQ(sim["disturbances_applied_count"], 2);

  // scenario.yaml records the disturbances (and reads back as the same scenario).
  const std::string yaml = Slurp(out / "scenario.yaml");
  EXPECT_NE(yaml.find("pushes: [{at: 0.5"), std::string::npos) << yaml;
  EXPECT_NE(yaml.find("velocity_kicks: {body: \"pelvis\", every: [1.2, 1.2]"), std::string::npos)
      << yaml;

  // logger resim re-applies the logged scenario's disturbances: the states bit for bit.
  const fs::path resim_log = Root() / "small_a" / "resim.log";
  testing::Process resim({testing::BinPath("logger"), "resim", (out / "run.lcmlog").string()},
                         resim_log.string());
  EXPECT_EQ(resim.Wait(300).value_or(-1), 0) << Slurp(resim_log);
  EXPECT_NE(Slurp(resim_log).find("REPRODUCED: reproduced 102 states bit for bit up to physics "
                                  "step 1000"),
            std::string::npos)
      << Slurp(resim_log);

  if (!::testing::Test::HasFailure()) {
    std::error_code ignored;
    fs::remove_all(Root(), ignored);
  }
}

// Measured: 500 N forward for 0.2 s at 0.5 s (100 N s, ~1.9 m/s of the COM) falls at 1.44 s;
// 300 N forward (60 N s) leaves the pelvis at 0.26 m, above the 0.2 m fall line, and 300 N
// sideways is recovered from (pelvis above 0.96 m).
TEST(DisturbanceScenario, ABigPushKnocksStandOverWithinThreeSeconds) {
  const fs::path dir = Root() / "big";
  const std::string yaml = std::string(kStand) + "episode_seconds: 4\n" +
                           "pushes: [{at: 0.5, body: pelvis, force: [500, 0, 0], duration: 0.2}]\n";
  ASSERT_EQ(RunToEnd(dir, yaml), 0) << Slurp(dir / "hbmpc.log");
  const nlohmann::json s = testing::ReadJson(dir / "out/summary.json");
  std::printf("Stand with 100 N s at 0.5 s: fell %s at %.3f s, score %.3f\n",
              s["fell"].dump().c_str(), s["fall_time"].get<double>(), s["score"].get<double>());
  ASSERT_TRUE(s["fell"].get<bool>()) << s.dump();
  EXPECT_GE(s["fall_time"].get<double>(), 0.5);
  EXPECT_LE(s["fall_time"].get<double>(), 3.5);
  EXPECT_EQ(s["disturbances"]["applied"], 1);
  EXPECT_EQ(s["disturbances"]["falls_within_3s"], 1);
  EXPECT_DOUBLE_EQ(s["disturbances"]["largest_impulse"].get<double>(), 100.0);
  EXPECT_EQ(s["disturbances"]["largest_impulse_survived"], 0.0);
  if (!::testing::Test::HasFailure()) {
    std::error_code ignored;
    fs::remove_all(dir, ignored);
  }
}

}  // namespace
}  // namespace hbmpc
