// Campaign files: strict parsing, the cross product, stable run ids, shards and run commands.

#include "launcher/campaign.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <set>

#include "scenario/scenario.h"

namespace hbmpc::launcher {
namespace {

namespace fs = std::filesystem;

// A folder with base.yaml (a scripted Stand) and the given campaign as campaign.yaml.
std::string WriteCampaign(const std::string& name, const std::string& text) {
  const fs::path dir =
      fs::temp_directory_path() / ("hbmpc_campaign_test_" + std::to_string(getpid())) / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  std::ofstream(dir / "base.yaml") << "task: stand\nplanner: scripted\nepisode_seconds: 1\n";
  std::ofstream(dir / "campaign.yaml") << text;
  return (dir / "campaign.yaml").string();
}

std::string ErrorOf(const std::string& text) {
  const std::string path = WriteCampaign("error", text);
  try {
    LoadCampaign(path);
  } catch (const CampaignError& e) {
    return e.what();
  }
  return "no error";
}

TEST(Campaign, ErrorsNameTheFileTheKeyAndWhatIsAllowed) {
  const std::string unknown = ErrorOf("name: x\nbase: base.yaml\naxes: {seed: [0]}\nseeds: 3\n");
  EXPECT_NE(unknown.find("campaign.yaml: key 'seeds': unknown key; allowed: name, base, axes"),
            std::string::npos)
      << unknown;
  EXPECT_NE(ErrorOf("name: x\naxes: {seed: [0]}\n").find("key 'base': missing"), std::string::npos);
  EXPECT_NE(ErrorOf("name: x\nbase: nowhere.yaml\naxes: {seed: [0]}\n").find("no scenario file"),
            std::string::npos);
  EXPECT_NE(ErrorOf("name: x\nbase: base.yaml\naxes: {seed: []}\n")
                .find("key 'axes.seed': expected a non-empty list"),
            std::string::npos);
  EXPECT_NE(ErrorOf("name: x\nbase: base.yaml\naxes: {seed: [1, 1]}\n").find("listed twice"),
            std::string::npos);
  EXPECT_NE(ErrorOf("name: x\nbase: base.yaml\naxes: {seed: [0]}\nper_task: {run: {seed: 1}}\n")
                .find("key 'per_task.run': unknown task; allowed: stand | walk | push"),
            std::string::npos);
  // A value the scenario rejects: the message names the run and passes on the scenario's reasons.
  const std::string bad_cost = ErrorOf("name: x\nbase: base.yaml\naxes: {cost: [shaped, fancy]}\n");
  EXPECT_NE(bad_cost.find("campaign.yaml: run fancy: "), std::string::npos) << bad_cost;
  EXPECT_NE(bad_cost.find("'fancy' is not one of shaped | hb"), std::string::npos) << bad_cost;
  const std::string bad_key = ErrorOf("name: x\nbase: base.yaml\naxes: {colour: [red]}\n");
  EXPECT_NE(bad_key.find("colour"), std::string::npos) << bad_key;
}

TEST(Campaign, TheCrossProductHasOneRunPerCombinationWithStableIds) {
  const Campaign c = LoadCampaign(
      WriteCampaign("product",
                    "name: p\nbase: base.yaml\naxes:\n  seed: [0, 1, 2]\n  cost: [shaped, hb]\n"
                    "  task: [stand, push]\n"));
  const std::vector<CampaignRun> runs = ExpandRuns(c);
  ASSERT_EQ(runs.size(), 12u);  // 3 seeds × 2 costs × 2 tasks
  // Task, cost, then seed, whatever order the file lists the axes in.
  EXPECT_EQ(runs[0].id, "stand-shaped-seed0");
  EXPECT_EQ(runs[1].id, "stand-shaped-seed1");
  EXPECT_EQ(runs[3].id, "stand-hb-seed0");
  EXPECT_EQ(runs[11].id, "push-hb-seed2");
  std::set<std::string> ids;
  for (const auto& r : runs) ids.insert(r.id);
  EXPECT_EQ(ids.size(), runs.size());

  const Campaign reordered =
      LoadCampaign(WriteCampaign("reordered",
                                 "name: p\nbase: base.yaml\naxes:\n  task: [stand, push]\n"
                                 "  cost: [shaped, hb]\n  seed: [0, 1, 2]\n"));
  const std::vector<CampaignRun> again = ExpandRuns(reordered);
  ASSERT_EQ(again.size(), runs.size());
  for (size_t i = 0; i < runs.size(); ++i) EXPECT_EQ(again[i].id, runs[i].id);
}

TEST(Campaign, SetAndPerTaskOverridesReachTheScenario) {
  const Campaign c = LoadCampaign(
      WriteCampaign("overrides",
                    "name: o\nbase: base.yaml\naxes: {task: [stand, push], seed: [4]}\n"
                    "set: {iterations: 2}\nper_task:\n  push: {iterations: 5, "
                    "planner_settings.horizon: 1.0}\n"));
  const std::vector<CampaignRun> runs = ExpandRuns(c);
  ASSERT_EQ(runs.size(), 2u);
  const scenario::Scenario stand = scenario::LoadScenario(c.base, runs[0].overrides);
  const scenario::Scenario push = scenario::LoadScenario(c.base, runs[1].overrides);
  EXPECT_EQ(stand.task, "stand");
  EXPECT_EQ(stand.iterations, 2);
  EXPECT_EQ(stand.seed, 4);
  EXPECT_TRUE(stand.planner_settings.empty());
  EXPECT_EQ(push.task, "push");
  EXPECT_EQ(push.iterations, 5);  // per_task comes after set
  EXPECT_DOUBLE_EQ(push.planner_settings.at("horizon"), 1.0);
  EXPECT_EQ(push.planner, "scripted");  // from the base
}

TEST(Campaign, ShardsAreDisjointAndCoverEveryRun) {
  const Campaign c = LoadCampaign(WriteCampaign(
      "shards", "name: s\nbase: base.yaml\naxes: {cost: [shaped, hb], seed: [0, 1, 2, 3, 4]}\n"));
  const std::vector<CampaignRun> runs = ExpandRuns(c);
  ASSERT_EQ(runs.size(), 10u);
  for (int count : {1, 2, 3, 4, 10, 13}) {
    std::multiset<std::string> seen;
    for (int index = 1; index <= count; ++index) {
      const auto shard = ShardRuns(runs, index, count);
      EXPECT_LE(shard.size(), runs.size() / count + 1);
      EXPECT_GE(shard.size(), runs.size() / count);
      for (const auto& r : shard) seen.insert(r.id);
    }
    ASSERT_EQ(seen.size(), runs.size()) << count << " shards";
    for (const auto& r : runs) EXPECT_EQ(seen.count(r.id), 1u) << r.id;
  }
  EXPECT_EQ(ShardRuns(runs, 2, 3)[0].id, runs[1].id);
  EXPECT_EQ(ShardRuns(runs, 2, 3)[1].id, runs[4].id);
}

TEST(Campaign, ShardTextIsIndexSlashCount) {
  EXPECT_EQ(ParseShard("2/4"), std::make_pair(2, 4));
  EXPECT_EQ(ParseShard("1/1"), std::make_pair(1, 1));
  for (const char* bad : {"0/2", "3/2", "2", "a/b", "1/2x", "1-2", "-1/2"}) {
    EXPECT_THROW(ParseShard(bad), CampaignError) << bad;
  }
}

TEST(Campaign, TheRunCommandIsSelfContained) {
  const Campaign c = LoadCampaign(WriteCampaign(
      "command", "name: c\nbase: base.yaml\naxes: {seed: [7]}\nset: {walk_speed: 0.5}\n"));
  const auto runs = ExpandRuns(c);
  const auto argv = RunCommand(c, runs[0], "/bin/hbmpc", "/tmp/out dir");
  const std::vector<std::string> expected = {"/bin/hbmpc",     "run",    c.base,
                                             "--set",          "seed=7", "--set",
                                             "walk_speed=0.5", "--out",  "/tmp/out dir/runs/seed7",
                                             "--quiet"};
  EXPECT_EQ(argv, expected);
  EXPECT_TRUE(fs::path(c.base).is_absolute());
  EXPECT_EQ(ShellLine({"/a/b", "x=1", "two words", "it's"}), "/a/b x=1 'two words' 'it'\\''s'");
}

// One perturbation at a time: the unperturbed runs once, each sweep's values crossed with the axes.
constexpr char kSweeps[] =
    "name: r\nbase: base.yaml\naxes: {task: [stand, push], seed: [0, 1]}\n"
    "set: {episode_seconds: 2}\n"
    "sweeps:\n"
    "  friction: {key: plant.friction, values: [0.5, 0.3], nominal: 1.0}\n"
    "  payload:\n"
    "    key: plant.payload.mass\n"
    "    values: [10]\n"
    "    nominal: 0\n"
    "    set: {plant.payload.body: torso_link, plant.payload.pos: [0, 0, 0.1]}\n"
    "  gains: {key: plant.servo_gain_scale.all, values: [0.7], axes: {task: [stand]}}\n";

TEST(Campaign, SweepsVaryOnePerturbationAtATimeBesideTheUnperturbedRuns) {
  const Campaign c = LoadCampaign(WriteCampaign("sweeps", kSweeps));
  const std::vector<CampaignRun> runs = ExpandRuns(c);
  // 4 unperturbed (2 tasks × 2 seeds), friction 2 × 4, payload 1 × 4, gains 1 × 2 (Stand only).
  std::vector<std::string> ids;
  for (const auto& r : runs) ids.push_back(r.id);
  const std::vector<std::string> expected = {"stand-seed0",
                                             "stand-seed1",
                                             "push-seed0",
                                             "push-seed1",
                                             "stand-friction0.5-seed0",
                                             "stand-friction0.5-seed1",
                                             "stand-friction0.3-seed0",
                                             "stand-friction0.3-seed1",
                                             "push-friction0.5-seed0",
                                             "push-friction0.5-seed1",
                                             "push-friction0.3-seed0",
                                             "push-friction0.3-seed1",
                                             "stand-payload10-seed0",
                                             "stand-payload10-seed1",
                                             "push-payload10-seed0",
                                             "push-payload10-seed1",
                                             "stand-gains0.7-seed0",
                                             "stand-gains0.7-seed1"};
  EXPECT_EQ(ids, expected);

  // An unperturbed run stands at the nominal of each sweep with one; gains has none.
  const std::vector<SweepPoint>& nominal = runs[2].points;
  ASSERT_EQ(nominal.size(), 2u);
  EXPECT_EQ(nominal[0].sweep, "friction");
  EXPECT_EQ(nominal[0].key, "plant.friction");
  EXPECT_EQ(nominal[0].value, "1.0");
  EXPECT_EQ(nominal[1].sweep, "payload");
  EXPECT_EQ(nominal[1].value, "0");
  EXPECT_EQ(runs[2].overrides,
            (std::vector<std::string>{"seed=0", "task=push", "episode_seconds=2"}));
  const scenario::Scenario plain = scenario::LoadScenario(runs[2].base, runs[2].overrides);
  EXPECT_FALSE(plain.plant.friction.has_value());
  EXPECT_FALSE(plain.plant.payload.has_value());

  // A sweep's run: the campaign's set, then its key and its set (one plant patch).
  const CampaignRun& payload = runs[14];
  ASSERT_EQ(payload.id, "push-payload10-seed0");
  EXPECT_EQ(
      payload.overrides,
      (std::vector<std::string>{"seed=0", "task=push", "episode_seconds=2", "plant.payload.mass=10",
                                "plant.payload.body=torso_link", "plant.payload.pos=[0, 0, 0.1]"}));
  ASSERT_EQ(payload.points.size(), 1u);
  EXPECT_EQ(payload.points[0].sweep, "payload");
  EXPECT_EQ(payload.points[0].value, "10");
  const scenario::Scenario heavy = scenario::LoadScenario(payload.base, payload.overrides);
  ASSERT_TRUE(heavy.plant.payload.has_value());
  EXPECT_EQ(heavy.plant.payload->body, "torso_link");
  EXPECT_EQ(heavy.plant.payload->mass, 10);
  EXPECT_EQ(heavy.plant.payload->pos[2], 0.1);
  EXPECT_EQ(heavy.episode_seconds, 2);
  const scenario::Scenario slippery = scenario::LoadScenario(runs[10].base, runs[10].overrides);
  EXPECT_EQ(runs[10].id, "push-friction0.3-seed0");
  EXPECT_EQ(slippery.plant.friction, 0.3);
  EXPECT_EQ(slippery.task, "push");
  const scenario::Scenario weak = scenario::LoadScenario(runs[16].base, runs[16].overrides);
  ASSERT_EQ(weak.plant.servo_gain_scale.count("all"), 1u);
  EXPECT_EQ(weak.plant.servo_gain_scale.at("all"), 0.7);

  // Shards of the union are disjoint and cover it, as for any campaign.
  std::multiset<std::string> seen;
  for (int i = 1; i <= 4; ++i) {
    for (const auto& r : ShardRuns(runs, i, 4)) seen.insert(r.id);
  }
  EXPECT_EQ(seen.size(), runs.size());
  EXPECT_EQ(std::set<std::string>(seen.begin(), seen.end()).size(), runs.size());
}

TEST(Campaign, APlainAxisOverAPerturbationKeyIsAPointToo) {
  const Campaign c = LoadCampaign(WriteCampaign(
      "plain_axis", "name: p\nbase: base.yaml\naxes: {plant.friction: [0.5, 1], seed: [3]}\n"));
  const auto runs = ExpandRuns(c);
  ASSERT_EQ(runs.size(), 2u);
  EXPECT_EQ(runs[0].id, "plant.friction0.5-seed3");
  ASSERT_EQ(runs[0].points.size(), 1u);
  EXPECT_EQ(runs[0].points[0].sweep, "plant.friction");
  EXPECT_EQ(runs[0].points[0].value, "0.5");
  EXPECT_TRUE(IsPerturbationKey("random_pushes.impulse"));
  EXPECT_TRUE(IsPerturbationKey("plan_delay_steps"));
  EXPECT_TRUE(IsPerturbationKey("sensor_noise.gyro_noise_density"));
  EXPECT_FALSE(IsPerturbationKey("state_source"));  // a configuration, not a perturbation
  EXPECT_FALSE(IsPerturbationKey("seed"));
  EXPECT_FALSE(IsPerturbationKey("planner_settings.horizon"));
}

TEST(Campaign, ABaseAxisGivesEachRunItsOwnScenarioFile) {
  const std::string path =
      WriteCampaign("base_axis",
                    "name: b\naxes: {base: [base.yaml, push.yaml], seed: [0]}\n"
                    "sweeps: {friction: {key: plant.friction, values: [0.5], nominal: 1,"
                    " axes: {base: [push.yaml]}}}\nper_task: {push: {iterations: 3}}\n");
  const fs::path dir = fs::path(path).parent_path();
  std::ofstream(dir / "push.yaml") << "base: base.yaml\ntask: push\n";
  const Campaign c = LoadCampaign(path);
  EXPECT_TRUE(c.base.empty());
  const auto runs = ExpandRuns(c);
  ASSERT_EQ(runs.size(), 3u);
  EXPECT_EQ(runs[0].id, "base-seed0");
  EXPECT_EQ(runs[1].id, "push-seed0");
  EXPECT_EQ(runs[2].id, "push-friction0.5-seed0");
  EXPECT_EQ(runs[2].base, (dir / "push.yaml").lexically_normal().string());
  EXPECT_TRUE(fs::path(runs[2].base).is_absolute());
  // The friction sweep covers only push.yaml's runs, so only that unperturbed run stands for it.
  EXPECT_TRUE(runs[0].points.empty());
  ASSERT_EQ(runs[1].points.size(), 1u);
  EXPECT_EQ(runs[1].overrides, (std::vector<std::string>{"seed=0", "iterations=3"}));  // per_task
  const auto argv = RunCommand(c, runs[2], "/bin/hbmpc", "/out");
  EXPECT_EQ(argv[2], runs[2].base);
  EXPECT_EQ(argv[argv.size() - 2], "/out/runs/push-friction0.5-seed0");
}

TEST(Campaign, SweepErrorsNameTheKeyAndWhatIsAllowed) {
  const std::string head = "name: x\nbase: base.yaml\naxes: {seed: [0]}\n";
  auto error = [&](const std::string& sweeps) { return ErrorOf(head + sweeps); };
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"sweeps: {f: {key: plant.friction, values: [0.5], colour: 1}}",
       "key 'sweeps.f.colour': unknown key; allowed: key, values, nominal, set, axes"},
      {"sweeps: {f: {values: [0.5]}}", "key 'sweeps.f.key': missing"},
      {"sweeps: {f: {key: plant.friction}}", "key 'sweeps.f.values': missing"},
      {"sweeps: {f: {key: plant.friction, values: []}}",
       "key 'sweeps.f.values': expected a non-empty list"},
      {"sweeps: {f: {key: plant.friction, values: [0.5, 0.5]}}", "'0.5' is listed twice"},
      {"sweeps: {f: {key: plant.friction, values: [0.5, 1], nominal: 1}}",
       "key 'sweeps.f.nominal': '1' is also in values"},
      {"sweeps: {Friction: {key: plant.friction, values: [0.5]}}",
       "key 'sweeps.Friction': a sweep's name is part of run ids: use a-z, 0-9 and _"},
      {"sweeps: {f: {key: seed, values: [1]}}",
       "key 'sweeps.f.key': 'seed' is also an axis; a sweep varies its key alone"},
      {"sweeps: {f: {key: plant.friction, values: [0.5], axes: {task: [walk]}}}",
       "key 'sweeps.f.axes.task': a sweep's axes replace the campaign's axes of the same key; "
       "allowed: seed"},
      {"sweeps: [plant.friction]", "key 'sweeps': expected a map of name: {key, values"},
      // A value the scenario rejects names the run.
      {"sweeps: {f: {key: plant.friction, values: [-1]}}", "run f_1-seed0: "},
      // What only the scene can tell: a payload on a body the robot does not have.
      {"sweeps: {p: {key: plant.payload.mass, values: [5], set: {plant.payload.body: box}}}",
       "run p5-seed0: "},
      // Real time has its own latency; the lockstep delay is refused before anything runs.
      {"sweeps: {d: {key: plan_delay_steps, values: [2]}}\nset: {planner: ilqg, clock: realtime}",
       "run d2-seed0: "},
  };
  for (const auto& [text, wanted] : cases) {
    const std::string e = error(text);
    EXPECT_NE(e.find(wanted), std::string::npos) << text << "\n" << e;
  }
  EXPECT_NE(error("sweeps: {d: {key: plan_delay_steps, values: [2]}}\nset: {planner: ilqg, "
                  "clock: realtime}")
                .find("plan_delay_steps"),
            std::string::npos);
  EXPECT_NE(ErrorOf("name: x\nsweeps: {f: {key: plant.friction, values: [0.5], nominal: 1}}\n"
                    "base: base.yaml\n")
                .find("key 'sweeps.f.nominal': needs axes"),
            std::string::npos);
  EXPECT_NE(ErrorOf("name: x\nbase: base.yaml\naxes: {base: [base.yaml], seed: [0]}\n")
                .find("key 'base': given both here and as an axis"),
            std::string::npos);
  EXPECT_NE(ErrorOf("name: x\naxes: {base: [nowhere.yaml]}\n")
                .find("key 'axes.base': no scenario file at"),
            std::string::npos);
  EXPECT_NE(ErrorOf("name: x\nbase: base.yaml\n").find("key 'axes': missing"), std::string::npos);
}

TEST(Campaign, ListValuesInSetAreWrittenAsFlowYaml) {
  const Campaign c =
      LoadCampaign(WriteCampaign("flow",
                                 "name: f\nbase: base.yaml\naxes: {seed: [0]}\n"
                                 "set: {plant_randomization.friction: [0.5, 0.9]}\n"));
  const auto runs = ExpandRuns(c);
  ASSERT_EQ(runs.size(), 1u);
  EXPECT_EQ(runs[0].overrides.back(), "plant_randomization.friction=[0.5, 0.9]");
  const scenario::Scenario s = scenario::LoadScenario(runs[0].base, runs[0].overrides);
  ASSERT_TRUE(s.plant_randomization.friction.has_value());
  EXPECT_EQ(s.plant_randomization.friction->hi, 0.9);
}

// A null drops a section the base sets: benchmark.yaml's Walk and Push plan on the shipped scene
// although stand.yaml, their base, plans on a conservative one.
TEST(Campaign, ANullInPerTaskDropsTheBasesSection) {
  const std::string path =
      WriteCampaign("null",
                    "name: n\nbase: conservative.yaml\naxes: {task: [stand, walk]}\n"
                    "per_task: {walk: {planner_model: ~}}\n");
  std::ofstream(fs::path(path).parent_path() / "conservative.yaml")
      << "task: stand\nplanner: scripted\nplanner_model: {friction: 0.5}\n";
  const auto runs = ExpandRuns(LoadCampaign(path));
  ASSERT_EQ(runs.size(), 2u);
  EXPECT_EQ(runs[1].overrides.back(), "planner_model=~");
  EXPECT_FALSE(scenario::LoadScenario(runs[0].base, runs[0].overrides).planner_model.IsDefault());
  EXPECT_TRUE(scenario::LoadScenario(runs[1].base, runs[1].overrides).planner_model.IsDefault());
}

}  // namespace
}  // namespace hbmpc::launcher
