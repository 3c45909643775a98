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

}  // namespace
}  // namespace hbmpc::launcher
