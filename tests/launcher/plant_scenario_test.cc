// Issue 19, part 1: the plant is not the model, through `hbmpc run` with every process real. A
// short lockstep iLQG Stand on a plant with friction 0.5 and 5 kg on the torso: plans made on the
// shipped scene still apply, the sim's and the run's summaries and the log's metadata report the
// plant, the episode differs from the nominal one, reruns bit for bit, and the planner's model is
// the shipped scene's interface.

#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <system_error>
#include <vector>

#include "logger/decoded_log.h"
#include "model/fingerprint.h"
#include "model/model.h"
#include "tests/support/hbmpc_run.h"
#include "tests/support/heartbeat_counter.h"
#include "tests/support/process.h"

namespace hbmpc {
namespace {

namespace fs = std::filesystem;
using hbmpc_msgs::heartbeat_t;
using testing::RunToEnd;
using testing::Slurp;

const fs::path& Root() {
  static const fs::path root = testing::ScratchRoot("plant_test");
  return root;
}

// The last heartbeat of each process in the log.
std::map<std::string, heartbeat_t> LastHeartbeats(const logger::DecodedLog& log) {
  std::map<std::string, heartbeat_t> last;
  for (const auto& e : log.events) {
    if (const auto* h = std::get_if<heartbeat_t>(&e.message)) last[h->process] = *h;
  }
  return last;
}

// Measured: score 47.772859 on the plant, 48.054120 nominal; 12 s of wall time for the three
// runs on 2 busy cores.
TEST(PlantScenario, StandOnAHeavierSlipperierPlantPlansOnTheShippedSceneAndReportsThePlant) {
  const std::string nominal =
      "task: stand\nplanner: ilqg\ncost: shaped\nclock: lockstep\nepisode_seconds: 1\nseed: 0\n";
  const std::string planted =
      nominal + "plant: {friction: 0.5, payload: {body: torso_link, mass: 5, pos: [0, 0, 0]}}\n";
  const nlohmann::json expected = {
      {"friction", 0.5},
      {"payload", {{"body", "torso_link"}, {"mass", 5.0}, {"pos", {0.0, 0.0, 0.0}}}},
      {"mass_scale", 1.0},
      {"servo_gain_scale", nlohmann::json::object()},
      {"joint_damping_scale", 1.0},
      {"armature_scale", 1.0},
      {"push_box_mass", nullptr},
      {"push_box_friction", nullptr}};

  std::vector<nlohmann::json> summaries;
  for (const char* name : {"plant_a", "plant_b", "nominal"}) {
    const fs::path dir = Root() / name;
    ASSERT_EQ(RunToEnd(dir, name == std::string("nominal") ? nominal : planted), 0)
        << Slurp(dir / "hbmpc.log");
    summaries.push_back(testing::ReadJson(dir / "out/summary.json"));
  }
  const nlohmann::json& a = summaries[0];
  std::printf("Stand 1 s: score %.6f on the plant, %.6f nominal\n", a["score"].get<double>(),
              summaries[2]["score"].get<double>());
  EXPECT_EQ(a["env_steps"], 50);
  EXPECT_EQ(a["plant"], expected) << a["plant"].dump();
  EXPECT_FALSE(summaries[2].contains("plant")) << "a nominal run reports no plant";
  // Lockstep on a plant is as deterministic as without one.
  EXPECT_EQ(summaries[1]["rewards"], a["rewards"]);
  EXPECT_EQ(summaries[1]["score"].dump(), a["score"].dump());
  // The plant is really the sim's: the episode is another one.
  EXPECT_NE(summaries[2]["rewards"], a["rewards"]);

  const fs::path out = Root() / "plant_a" / "out";
  const nlohmann::json sim = testing::ReadJson(out / "sim_summary.json");
  EXPECT_EQ(sim["plant"], expected);
  EXPECT_EQ(sim["plant_seed"], 0);
  EXPECT_GT(sim["plan_steps"].get<int64_t>(), 0);
  EXPECT_EQ(sim["fallback_steps"], 0) << "every step after the first plan ran under a plan";
  EXPECT_NE(Slurp(out / "logs/sim_server.log").find("plant: episode "), std::string::npos);

  const logger::DecodedLog log = logger::LoadLog((out / "run.lcmlog").string(), bus::Channels{});
  ASSERT_NE(log.metadata(), nullptr);
  const std::string& config = log.metadata()->config_yaml;
  const std::string tag = "# plant_drawn: ";
  const size_t at = config.find(tag);
  ASSERT_NE(at, std::string::npos) << config;
  EXPECT_EQ(nlohmann::json::parse(config.substr(at + tag.size())), expected);

  // Plans made on the shipped scene apply: none refused for its model, and the planner's model is
  // the shipped scene's interface (the plant changes none of it: the sim's fingerprint is the
  // same).
  const auto beats = LastHeartbeats(log);
  ASSERT_TRUE(beats.count("sim_server") && beats.count("mpc_server"));
  const heartbeat_t& sim_beat = beats.at("sim_server");
  EXPECT_EQ(testing::Counter(sim_beat, "plan_rejected_wrong_model"), 0);
  EXPECT_GE(testing::Counter(sim_beat, "plan_accepted"), 49);
  const model::ModelPtr shipped = model::LoadModel(model::ResolveScene("stand"));
  EXPECT_EQ(beats.at("mpc_server").model_fingerprint, model::InterfaceFingerprint(shipped.get()));
  EXPECT_EQ(sim_beat.model_fingerprint, model::InterfaceFingerprint(shipped.get()));

  if (!::testing::Test::HasFailure()) {
    std::error_code ignored;
    fs::remove_all(Root(), ignored);
  }
}

// The converse: planner_model changes the planner's model alone. The sim runs the shipped scene
// (no plant, every plan accepted), the planner says what it plans on, summary.json records it, and
// the episode differs from the shipped planner's.
TEST(PlantScenario, APlannerModelIsThePlannersOnlyAndRecorded) {
  const std::string nominal =
      "task: stand\nplanner: ilqg\ncost: shaped\nclock: lockstep\nepisode_seconds: 1\nseed: 0\n";
  const std::string conservative = nominal + "planner_model: {servo_gain_scale: {all: 0.9}}\n";
  const fs::path dir = Root() / "planner_model", plain = Root() / "planner_model_nominal";
  ASSERT_EQ(RunToEnd(dir, conservative), 0) << Slurp(dir / "hbmpc.log");
  ASSERT_EQ(RunToEnd(plain, nominal), 0) << Slurp(plain / "hbmpc.log");
  const nlohmann::json summary = testing::ReadJson(dir / "out/summary.json");
  ASSERT_TRUE(summary.contains("planner_model")) << summary.dump();
  EXPECT_EQ(summary["planner_model"]["servo_gain_scale"], (nlohmann::json{{"all", 0.9}}));
  EXPECT_FALSE(summary.contains("plant"));
  EXPECT_FALSE(testing::ReadJson(plain / "out/summary.json").contains("planner_model"));
  EXPECT_NE(summary["rewards"], testing::ReadJson(plain / "out/summary.json")["rewards"]);
  EXPECT_NE(Slurp(dir / "out/logs/mpc_server.log").find("planning on a changed model"),
            std::string::npos);
  EXPECT_TRUE(testing::ReadJson(dir / "out/sim_summary.json")["plant"].is_null());
  const logger::DecodedLog log =
      logger::LoadLog((dir / "out/run.lcmlog").string(), bus::Channels{});
  const auto beats = LastHeartbeats(log);
  ASSERT_TRUE(beats.count("sim_server") && beats.count("mpc_server"));
  EXPECT_EQ(testing::Counter(beats.at("sim_server"), "plan_rejected_wrong_model"), 0);
  EXPECT_GE(testing::Counter(beats.at("sim_server"), "plan_accepted"), 49);
  const model::ModelPtr shipped = model::LoadModel(model::ResolveScene("stand"));
  EXPECT_EQ(beats.at("mpc_server").model_fingerprint, model::InterfaceFingerprint(shipped.get()));
  if (!::testing::Test::HasFailure()) {
    std::error_code ignored;
    fs::remove_all(dir, ignored);
    fs::remove_all(plain, ignored);
  }
}

}  // namespace
}  // namespace hbmpc
