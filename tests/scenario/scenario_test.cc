// Scenario files: every mistake is an error naming the file, the key and what is allowed.

#include "scenario/scenario.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

namespace hbmpc::scenario {
namespace {

std::string Write(const std::string& text) {
  static int n = 0;
  const auto path =
      std::filesystem::temp_directory_path() /
      ("hbmpc_scenario_test_" + std::to_string(getpid()) + "_" + std::to_string(n++) + ".yaml");
  std::ofstream(path) << text;
  return path.string();
}

// The error message of loading `text`, or "" if it loaded.
std::string ErrorOf(const std::string& text, const std::vector<std::string>& overrides = {}) {
  try {
    LoadScenario(Write(text), overrides);
  } catch (const ScenarioError& e) {
    return e.what();
  }
  return "";
}

TEST(Scenario, LoadsEveryKeyAndFillsDefaults) {
  const std::string path = Write(R"(
task: push
protocol: extended
episode_seconds: 60
planner: sampling
planner_settings: {num_candidates: 20, horizon: 1.0}
cost: hb
cost_parameters: {weight.posture: 0.5}
clock: realtime
plan_every: 5
iterations: 3
threads: 2
seed: 11
reset_noise: 0.02
walk_speed: 1.5
timeout_seconds: 600
)");
  const Scenario s = LoadScenario(path);
  EXPECT_EQ(s.task, "push");
  EXPECT_EQ(s.scene, "push");  // the task's scene by default
  EXPECT_EQ(s.protocol, "extended");
  EXPECT_EQ(s.episode_seconds, 60);
  EXPECT_EQ(s.planner, "sampling");
  EXPECT_EQ(s.planner_settings.at("num_candidates"), 20);
  EXPECT_EQ(s.cost, "hb");
  EXPECT_EQ(s.cost_parameters.at("weight.posture"), 0.5);
  EXPECT_EQ(s.clock, "realtime");
  EXPECT_EQ(s.plan_every, 5);
  EXPECT_EQ(s.iterations, 3);
  EXPECT_EQ(s.threads, 2);
  EXPECT_EQ(s.seed, 11);
  EXPECT_EQ(s.reset_noise, 0.02);
  EXPECT_EQ(s.walk_speed, 1.5);
  EXPECT_EQ(s.reward_variant, "humanoidbench");  // default
  // The resolved YAML loads back to the same scenario.
  const Scenario again = LoadScenario(Write(ToYaml(s)));
  EXPECT_EQ(ToYaml(again), ToYaml(s));
}

TEST(Scenario, OverridesApplyInOrderIncludingMapEntries) {
  const std::string path = Write("task: stand\nseed: 1\n");
  const Scenario s = LoadScenario(path, {"seed=4", "clock=realtime", "planner_settings.horizon=0.5",
                                         "cost_parameters.weight.height=7", "seed=5"});
  EXPECT_EQ(s.seed, 5);
  EXPECT_EQ(s.clock, "realtime");
  EXPECT_EQ(s.planner_settings.at("horizon"), 0.5);
  EXPECT_EQ(s.cost_parameters.at("weight.height"), 7);
}

TEST(Scenario, ErrorsNameTheFileTheKeyAndWhatIsAllowed) {
  const std::string unknown = ErrorOf("task: stand\nplaner: ilqg\n");
  EXPECT_NE(unknown.find(".yaml: key 'planer'"), std::string::npos) << unknown;
  EXPECT_NE(unknown.find("allowed:"), std::string::npos) << unknown;
  EXPECT_NE(unknown.find("planner"), std::string::npos) << unknown;

  const std::string choice = ErrorOf("task: run\n");
  EXPECT_NE(choice.find("key 'task'"), std::string::npos) << choice;
  EXPECT_NE(choice.find("stand | walk | push"), std::string::npos) << choice;

  const std::string type = ErrorOf("task: stand\nplan_every: often\n");
  EXPECT_NE(type.find("key 'plan_every'"), std::string::npos) << type;
  EXPECT_NE(type.find("not an integer"), std::string::npos) << type;

  const std::string range = ErrorOf("task: stand\nreset_noise: 2\n");
  EXPECT_NE(range.find("key 'reset_noise'"), std::string::npos) << range;
  EXPECT_NE(range.find("[0, 1]"), std::string::npos) << range;

  const std::string map = ErrorOf("task: stand\nplanner_settings: {horizon: long}\n");
  EXPECT_NE(map.find("planner_settings.horizon"), std::string::npos) << map;

  EXPECT_NE(ErrorOf("protocol: paper\n").find("'task' is required"), std::string::npos);
  EXPECT_NE(ErrorOf("task: [stand\n").find("not valid YAML"), std::string::npos);
  EXPECT_NE(ErrorOf("- task\n- stand\n").find("YAML map"), std::string::npos);
  EXPECT_NE(ErrorOf("task: stand\n", {"seed"}).find("--set seed: expected key=value"),
            std::string::npos);
  EXPECT_NE(ErrorOf("task: stand\n", {"clock=fast"}).find("lockstep | realtime"),
            std::string::npos);
  try {
    LoadScenario("/nonexistent/walk.yaml");
    FAIL() << "a missing file must be an error";
  } catch (const ScenarioError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/walk.yaml: no such scenario file"),
              std::string::npos);
  }
}

TEST(Scenario, WalkScheduleAsAListOrAsTextAndRefusedWhereItCannotApply) {
  const std::string base = "task: walk\nprotocol: extended\nepisode_seconds: 20\n";
  const Scenario list = LoadScenario(Write(
      base + "walk_schedule:\n  - {at: 0, speed: 1.0}\n  - {at: 8, speed: 0.6, direction: 30}\n"));
  ASSERT_EQ(list.walk_schedule.size(), 2u);
  EXPECT_EQ(list.walk_schedule[1].from_time, 8.0);
  EXPECT_EQ(list.walk_schedule[1].speed, 0.6);
  EXPECT_EQ(list.walk_schedule[1].direction_deg, 30.0);
  EXPECT_EQ(list.walk_schedule[0].direction_deg, 0.0);
  const Scenario text = LoadScenario(Write(base), {"walk_schedule=0:1:0,8:0.6:30"});
  EXPECT_EQ(task_manager::FormatWalkSchedule(text.walk_schedule),
            task_manager::FormatWalkSchedule(list.walk_schedule));
  // The resolved YAML loads back to the same schedule.
  const Scenario again = LoadScenario(Write(ToYaml(list)));
  EXPECT_EQ(task_manager::FormatWalkSchedule(again.walk_schedule), "0:1:0,8:0.6:30");

  const std::string where = "key 'walk_schedule'";
  const std::string late = ErrorOf(base + "walk_schedule: [{at: 2, speed: 1}]\n");
  EXPECT_NE(late.find(where), std::string::npos) << late;
  EXPECT_NE(late.find("start at time 0"), std::string::npos) << late;
  const std::string field = ErrorOf(base + "walk_schedule: [{at: 0, speed: 1, heading: 9}]\n");
  EXPECT_NE(field.find("key 'walk_schedule[0]': unknown field 'heading'"), std::string::npos)
      << field;
  const std::string stand =
      ErrorOf("task: stand\nprotocol: extended\nepisode_seconds: 2\nwalk_schedule: '0:1:0'\n");
  EXPECT_NE(stand.find("only task walk"), std::string::npos) << stand;
  const std::string hb = ErrorOf("task: walk\nwalk_schedule: '0:1:0'\n");
  EXPECT_NE(hb.find("protocol: extended"), std::string::npos) << hb;
  const std::string owned =
      ErrorOf(base + "walk_schedule: '0:1:0'\ncost_parameters: {goal.speed: 1.15}\n");
  EXPECT_NE(owned.find("goal.speed_offset"), std::string::npos) << owned;
}

TEST(Scenario, RealtimeRateSlowsTheClockWithinItsRange) {
  EXPECT_EQ(LoadScenario(Write("task: stand\n")).realtime_rate, 1.0);
  EXPECT_EQ(LoadScenario(Write("task: stand\n"), {"realtime_rate=0.25"}).realtime_rate, 0.25);
  const std::string zero = ErrorOf("task: stand\nrealtime_rate: 0\n");
  EXPECT_NE(zero.find("key 'realtime_rate'"), std::string::npos) << zero;
  EXPECT_NE(zero.find("[0.001, 100]"), std::string::npos) << zero;
}

TEST(Scenario, BaseFileFirstThenTheFilesOwnKeysWithMapsMerged) {
  const std::string base = Write(
      "task: walk\nseed: 4\nplanner_settings: {horizon: 0.5, derivative_skip: 1}\n"
      "cost_parameters: {weight.walk: 40}\n");
  const std::string name = std::filesystem::path(base).filename().string();
  const Scenario s = LoadScenario(
      Write("base: " + name + "\nclock: realtime\nplanner_settings: {derivative_skip: 3}\n"),
      {"seed=7"});
  EXPECT_EQ(s.task, "walk");
  EXPECT_EQ(s.clock, "realtime");
  EXPECT_EQ(s.seed, 7);
  EXPECT_EQ(s.planner_settings,
            (std::map<std::string, double>{{"derivative_skip", 3}, {"horizon", 0.5}}));
  EXPECT_EQ(s.cost_parameters.at("weight.walk"), 40);

  const std::string missing = ErrorOf("base: no_such_file.yaml\ntask: stand\n");
  EXPECT_NE(missing.find("no_such_file.yaml: no such scenario file"), std::string::npos) << missing;
  const std::string looped = Write("task: stand\n");
  std::ofstream(looped) << "base: " << std::filesystem::path(looped).filename().string() << "\n";
  const std::string cycle =
      ErrorOf(std::string("base: ") + std::filesystem::path(looped).filename().string() + "\n");
  EXPECT_NE(cycle.find("key 'base'"), std::string::npos) << cycle;
  EXPECT_NE(cycle.find("a cycle?"), std::string::npos) << cycle;
}

TEST(Scenario, ShippedScenariosLoad) {
  for (const auto& entry : std::filesystem::directory_iterator(HBMPC_SCENARIOS_DIR)) {
    if (entry.path().extension() != ".yaml") continue;
    EXPECT_NO_THROW(LoadScenario(entry.path().string())) << entry.path();
  }
}

}  // namespace
}  // namespace hbmpc::scenario
