// The campaign report's numbers, checked against values worked by hand.

#include "launcher/eval_report.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

namespace hbmpc::launcher {
namespace {

TEST(EvalReport, SpreadInterpolatesBetweenOrderStatistics) {
  const Spread s = SpreadOf({4, 1, 3, 2});
  EXPECT_EQ(s.n, 4);
  EXPECT_DOUBLE_EQ(s.min, 1);
  EXPECT_DOUBLE_EQ(s.max, 4);
  EXPECT_DOUBLE_EQ(s.median, 2.5);
  EXPECT_DOUBLE_EQ(s.q1, 1.75);  // position 0.75 between 1 and 2
  EXPECT_DOUBLE_EQ(s.q3, 3.25);
  const Spread odd = SpreadOf({10, 30, 20, 50, 40});
  EXPECT_DOUBLE_EQ(odd.median, 30);
  EXPECT_DOUBLE_EQ(odd.q1, 20);
  EXPECT_DOUBLE_EQ(odd.q3, 40);
  EXPECT_EQ(SpreadOf({}).n, 0);
  EXPECT_DOUBLE_EQ(SpreadOf({7}).q3, 7);
}

TEST(EvalReport, MarkdownTableHasAHeaderRuleAndRejectsRaggedRows) {
  EXPECT_EQ(MarkdownTable({"a", "b"}, {{"1", "2"}}), "| a | b |\n| --- | --- |\n| 1 | 2 |\n");
  EXPECT_THROW(MarkdownTable({"a", "b"}, {{"1"}}), std::logic_error);
}

TEST(EvalReport, ReferenceLinesAreHumanoidBenchs) {
  EXPECT_EQ(SuccessBar("stand"), 800);
  EXPECT_EQ(SuccessBar("walk"), 700);
  EXPECT_EQ(SuccessBar("push"), 700);
  EXPECT_EQ(PublishedRlScore("walk"), 846);
}

TEST(EvalReport, PlannerTimesForScaleAreThePapersAndTheReferences) {
  EXPECT_EQ(ReferencePlannerTime("walk").reference_two_threads, 1779);
  EXPECT_EQ(ReferencePlannerTime("stand").reference_two_threads, 100);
  EXPECT_EQ(ReferencePlannerTime("push").reference_two_threads, 60);
  EXPECT_EQ(ReferencePlannerTime("walk").paper_m1, 1484.33);
  EXPECT_EQ(ReferencePlannerTime("nothing").reference_two_threads, 0);
}

TEST(EvalReport, ALongEpisodeIsScoredOverHumanoidBenchsFirstThousandSteps) {
  // 1000 steps or fewer (a fall ends it early): the episode's own score.
  EXPECT_EQ(HumanoidBenchEpisodeScore({{"env_steps", 1000}, {"score", 812.5}}), 812.5);
  EXPECT_EQ(HumanoidBenchEpisodeScore({{"env_steps", 40}, {"score", 31}}), 31);
  // 4000 steps of reward 0.5 then 1: the first 1000 sum to 500, the episode to 3500.
  std::vector<double> rewards(4000, 1.0);
  std::fill(rewards.begin(), rewards.begin() + 1000, 0.5);
  EXPECT_EQ(HumanoidBenchEpisodeScore({{"env_steps", 4000}, {"score", 3500}, {"rewards", rewards}}),
            500);
  EXPECT_TRUE(std::isnan(HumanoidBenchEpisodeScore({{"env_steps", 4000}, {"score", 3500}})));
}

nlohmann::json Summary(const std::string& task, const std::string& cost, double score, bool fell,
                       double smoothness, double iterations, double ms) {
  return {{"task", task},
          {"planner", "ilqg"},
          {"cost", cost},
          {"score", score},
          {"fell", fell},
          {"success", false},
          {"smoothness", smoothness},
          {"planner_iterations", iterations},
          {"planner_ms_median", ms},
          {"rewards", {1.0, 2.0}},
          {"sim_seconds", 0.04}};
}

TEST(EvalReport, TablesGroupRunsByTaskAndMethod) {
  ReportInput input;
  input.campaign_name = "hand";
  for (int seed = 0; seed < 3; ++seed) {
    input.runs.push_back({"stand-shaped-seed" + std::to_string(seed),
                          {{"task", "stand"}, {"cost", "shaped"}, {"seed", std::to_string(seed)}},
                          {}});
    input.runs.push_back({"stand-hb-seed" + std::to_string(seed),
                          {{"task", "stand"}, {"cost", "hb"}, {"seed", std::to_string(seed)}},
                          {}});
  }
  // shaped: scores 900, 850, 700 (two at or above the 800 bar); hb: one run not done.
  input.summaries = {Summary("stand", "shaped", 900, false, 0.5, 100, 20),
                     Summary("stand", "hb", 100, true, 2, 50, 10),
                     Summary("stand", "shaped", 850, false, 0.25, 200, 20),
                     nlohmann::json(),
                     Summary("stand", "shaped", 700, true, 1, 300, 20),
                     Summary("stand", "hb", 300, true, 4, 50, 10)};
  const std::string md = ReportMarkdown(input, {"fig1_scores.png"});
  EXPECT_NE(md.find("5 of 6 runs done; not done: stand-hb-seed1."), std::string::npos) << md;
  EXPECT_NE(md.find("| stand | ilqg/shaped | 3 | 850.0 | 700.0 | 900.0 | 775.0–875.0 | 2/3 (bar "
                    "800) | 1 | 0 | 848 | 850.0 |"),
            std::string::npos)
      << md;
  EXPECT_NE(md.find("| stand | ilqg/hb | 2 | 200.0 | 100.0 | 300.0 | 150.0–250.0 | 0/2 (bar 800) | "
                    "2 | 0 | 848 | 200.0 |"),
            std::string::npos)
      << md;
  EXPECT_NE(md.find("| stand | ilqg/shaped | 3 | 0.500 | 0.250 | 1.000 |"), std::string::npos);
  // Planner seconds per episode: iterations × ms: 100·20, 200·20, 300·20 ms → 2, 4, 6 s.
  EXPECT_NE(md.find("| stand | ilqg/shaped | 3 | 4.00 | 2.00 | 6.00 | 20.00 |"), std::string::npos)
      << md;
  EXPECT_NE(md.find("![scores per task and method](fig1_scores.png)"), std::string::npos);
  EXPECT_NE(md.find("fig3_walk_reward.png not made"), std::string::npos);

  const nlohmann::json data = ReportData(input);
  ASSERT_EQ(data["groups"].size(), 2u);
  EXPECT_EQ(data["groups"][0]["scores"], nlohmann::json({900, 850, 700}));
  EXPECT_EQ(data["groups"][0]["episode_scores"], nlohmann::json({900, 850, 700}));
  EXPECT_DOUBLE_EQ(data["groups"][0]["step_seconds"][0].get<double>(), 0.02);
  EXPECT_EQ(data["groups"][1]["cost"], "hb");
}

TEST(EvalReport, APlantIsWrittenAsTheKeysThatDifferFromTheShippedScene) {
  EXPECT_EQ(PlantText(nlohmann::json()), "nominal");
  const nlohmann::json defaults = {
      {"friction", nullptr},        {"payload", nullptr},
      {"mass_scale", 1.0},          {"servo_gain_scale", nlohmann::json::object()},
      {"joint_damping_scale", 1.0}, {"armature_scale", 1.0},
      {"push_box_mass", nullptr},   {"push_box_friction", nullptr}};
  EXPECT_EQ(PlantText(defaults), "nominal");
  nlohmann::json plant = defaults;
  plant["friction"] = 0.5;
  plant["payload"] = {{"body", "torso_link"}, {"mass", 5.0}, {"pos", {0.0, 0.0, 0.1}}};
  plant["servo_gain_scale"] = {{"knees", 0.85}};
  plant["joint_damping_scale"] = 2.0;
  EXPECT_EQ(PlantText(plant),
            "friction 0.5, joint_damping_scale 2.0, payload 5.0 kg on torso_link at (0.0, 0.0, "
            "0.1), servo_gain_scale.knees 0.85");
}

TEST(EvalReport, RunsOnAnotherPlantAreListedWithTheirPlantAndOnlyThen) {
  ReportInput input;
  input.campaign_name = "plants";
  input.runs = {{"walk-seed7", {{"task", "walk"}, {"seed", "7"}}, {}},
                {"walk-plant.friction=0.5-seed7",
                 {{"task", "walk"}, {"plant.friction", "0.5"}, {"seed", "7"}},
                 {}}};
  nlohmann::json nominal = Summary("walk", "shaped", 428.5, false, 1, 1, 1);
  nominal["seed"] = 7;
  nlohmann::json slippery = Summary("walk", "shaped", 27.1, true, 1, 1, 1);
  slippery["seed"] = 7;
  slippery["fall_time"] = 2.08;
  slippery["plant"] = {{"friction", 0.5}, {"payload", nullptr}, {"mass_scale", 1.0}};
  input.summaries = {nominal, nominal};
  EXPECT_EQ(ReportMarkdown(input, {}).find("## Plant"), std::string::npos)
      << "no plant section when every run is nominal";
  input.summaries = {nominal, slippery};
  const std::string md = ReportMarkdown(input, {});
  EXPECT_NE(md.find("## Plant — what each run's sim ran"), std::string::npos) << md;
  EXPECT_NE(md.find("| walk-seed7 | walk | ilqg/shaped | 7 | nominal | 428.5 | no |"),
            std::string::npos)
      << md;
  EXPECT_NE(md.find("| walk-plant.friction=0.5-seed7 | walk | ilqg/shaped plant.friction=0.5 | 7 "
                    "| friction 0.5 | 27.1 | at 2.08 s |"),
            std::string::npos)
      << md;
  EXPECT_LT(md.find("## Plant"), md.find("## Table 2")) << "deterministic: above Table 2";
}

// A robustness campaign's runs by hand: a friction sweep on lockstep and realtime Walk beside the
// unperturbed runs (nominal 1.0), and a push sweep (nominal 0) on Push with disturbances.
ReportInput RobustnessInput() {
  ReportInput input;
  input.campaign_name = "robust";
  const SweepPoint friction_nominal{"friction", "plant.friction", "1.0"};
  const SweepPoint push_nominal{"push", "random_pushes.impulse", "0"};
  auto run = [&](const std::string& id, const std::string& base, const std::string& seed,
                 std::vector<SweepPoint> points, nlohmann::json summary) {
    input.runs.push_back({id,
                          {{"base", "../scenarios/" + base + ".yaml"}, {"seed", seed}},
                          {},
                          "",
                          std::move(points)});
    input.summaries.push_back(std::move(summary));
  };
  auto summary = [](const std::string& task, const std::string& clock, double score, bool fell,
                    bool success) {
    nlohmann::json s = Summary(task, "shaped", score, fell, 1, 1, 1);
    s["clock"] = clock;
    s["success"] = success;
    return s;
  };
  run("walk-seed0", "walk", "0", {friction_nominal, push_nominal},
      summary("walk", "lockstep", 880, false, false));
  run("walk-seed1", "walk", "1", {friction_nominal, push_nominal},
      summary("walk", "lockstep", 870, false, false));
  run("push-seed0", "push", "0", {friction_nominal, push_nominal},
      summary("push", "lockstep", 950, false, true));
  run("walk_realtime-seed0", "walk_realtime", "0", {friction_nominal},
      summary("walk", "realtime", 850, false, false));
  run("walk-friction0.5-seed0", "walk", "0", {{"friction", "plant.friction", "0.5"}},
      summary("walk", "lockstep", 300, true, false));
  run("walk-friction0.5-seed1", "walk", "1", {{"friction", "plant.friction", "0.5"}},
      summary("walk", "lockstep", 860, false, false));
  run("walk_realtime-friction0.5-seed0", "walk_realtime", "0",
      {{"friction", "plant.friction", "0.5"}}, summary("walk", "realtime", 200, true, false));
  nlohmann::json pushed = summary("push", "lockstep", 900, false, true);
  pushed["disturbances"] = {{"applied", 2},         {"pushes", 2},
                            {"kicks", 0},           {"largest_impulse", 20},
                            {"falls_within_3s", 0}, {"largest_impulse_survived", 20}};
  run("push-push20-seed0", "push", "0", {{"push", "random_pushes.impulse", "20"}}, pushed);
  pushed = summary("push", "lockstep", 400, true, false);
  pushed["disturbances"] = {{"applied", 3},         {"pushes", 3},
                            {"kicks", 0},           {"largest_impulse", 20},
                            {"falls_within_3s", 1}, {"largest_impulse_survived", 20}};
  run("push-push20-seed1", "push", "1", {{"push", "random_pushes.impulse", "20"}}, pushed);
  // Not done: not counted anywhere.
  run("push-push20-seed2", "push", "2", {{"push", "random_pushes.impulse", "20"}}, nullptr);
  return input;
}

TEST(EvalReport, RobustnessCountsEachMagnitudePerLineInAscendingOrder) {
  const std::vector<RobustnessTable> tables = Robustness(RobustnessInput());
  ASSERT_EQ(tables.size(), 2u);
  const RobustnessTable& friction = tables[0];
  EXPECT_EQ(friction.perturbation, "friction");
  EXPECT_EQ(friction.key, "plant.friction");
  EXPECT_EQ(friction.figure, "robustness_friction.png");
  // Lines in campaign order: Walk (lockstep; push-seed0 is Push's), Push, realtime Walk.
  ASSERT_EQ(friction.lines.size(), 3u);
  EXPECT_EQ(friction.lines[0].line, "walk");
  EXPECT_EQ(friction.lines[1].line, "push");
  EXPECT_EQ(friction.lines[2].line, "walk_realtime");
  EXPECT_EQ(friction.lines[2].clock, "realtime");
  const RobustnessLine& walk = friction.lines[0];
  ASSERT_EQ(walk.points.size(), 2u);
  EXPECT_EQ(walk.points[0].value, "0.5");  // ascending, though the nominal came first
  EXPECT_EQ(walk.points[0].runs, 2);
  EXPECT_EQ(walk.points[0].falls, 1);
  EXPECT_DOUBLE_EQ(walk.points[0].score.median, 580);  // (300 + 860) / 2
  EXPECT_FALSE(walk.points[0].has_disturbances);
  EXPECT_EQ(walk.points[1].value, "1.0");
  EXPECT_DOUBLE_EQ(walk.points[1].magnitude, 1.0);
  EXPECT_DOUBLE_EQ(walk.points[1].score.median, 875);
  EXPECT_EQ(walk.points[1].falls, 0);

  const RobustnessTable& push = tables[1];
  ASSERT_EQ(push.lines.size(), 2u);
  EXPECT_EQ(push.lines[0].line, "walk");
  ASSERT_EQ(push.lines[1].line, "push");
  const RobustnessLine& pushed = push.lines[1];
  ASSERT_EQ(pushed.points.size(), 2u);
  EXPECT_EQ(pushed.points[0].successes, 1);
  EXPECT_FALSE(pushed.points[0].has_disturbances);
  const RobustnessPoint& twenty = pushed.points[1];
  EXPECT_EQ(twenty.runs, 2);  // the run not done is left out
  EXPECT_EQ(twenty.falls, 1);
  EXPECT_EQ(twenty.successes, 1);
  EXPECT_TRUE(twenty.has_disturbances);
  EXPECT_EQ(twenty.disturbances, 5);
  EXPECT_EQ(twenty.falls_within_3s, 1);
  EXPECT_DOUBLE_EQ(twenty.largest_impulse_survived, 20);
}

TEST(EvalReport, RobustnessSectionHasARowPerLineAndMagnitudeAndItsData) {
  const ReportInput input = RobustnessInput();
  const std::string md = ReportMarkdown(input, {"robustness_friction.png"});
  const size_t section = md.find("## Robustness — falls, successes and score against each");
  ASSERT_NE(section, std::string::npos) << md;
  EXPECT_LT(section, md.find("## Table 2")) << "deterministic: above Table 2";
  EXPECT_NE(md.find("### friction (`plant.friction`)"), std::string::npos) << md;
  for (const char* row : {
           "| walk | 0.5 | 2 | 1 | 0.50 | – | 580.0 | 300.0–860.0 | – | – | – |",
           "| walk | 1.0 | 2 | 0 | 0.00 | – | 875.0 | 870.0–880.0 | – | – | – |",
           "| walk_realtime | 0.5 | 1 | 1 | 1.00 | – | 200.0 | 200.0–200.0 | – | – | – |",
           "| push | 0 | 1 | 0 | 0.00 | 1/1 | 950.0 | 950.0–950.0 | – | – | – |",
           "| push | 20 | 2 | 1 | 0.50 | 1/2 | 650.0 | 400.0–900.0 | 5 | 1 | 20.0 |",
       }) {
    EXPECT_NE(md.find(row), std::string::npos) << row << "\n" << md;
  }
  EXPECT_NE(md.find("![friction: fall rate and median score](robustness_friction.png)"),
            std::string::npos);
  EXPECT_NE(md.find("(robustness_push.png not made"), std::string::npos);

  const nlohmann::json data = ReportData(input);
  ASSERT_EQ(data["robustness"].size(), 2u);
  const nlohmann::json& line = data["robustness"][1]["lines"][1];
  EXPECT_EQ(line["line"], "push");
  EXPECT_EQ(line["points"][0]["magnitude"], 0.0);
  EXPECT_TRUE(line["points"][0]["disturbances"].is_null());
  EXPECT_EQ(line["points"][1]["fall_rate"], 0.5);
  EXPECT_EQ(line["points"][1]["median_score"], 650.0);
  EXPECT_EQ(line["points"][1]["disturbances"], 5);
  EXPECT_EQ(data["robustness"][0]["figure"], "robustness_friction.png");
}

TEST(EvalReport, NoRobustnessSectionWithoutTwoMagnitudesToCompare) {
  ReportInput input = RobustnessInput();
  // Only the unperturbed runs: every perturbation at its nominal alone.
  input.runs.resize(4);
  input.summaries.resize(4);
  EXPECT_TRUE(Robustness(input).empty());
  EXPECT_EQ(ReportMarkdown(input, {}).find("## Robustness"), std::string::npos);
  EXPECT_TRUE(ReportData(input)["robustness"].empty());
  // A campaign without perturbations has none either (TablesGroupRunsByTaskAndMethod's runs).
  ReportInput plain;
  plain.runs = {{"stand-seed0", {{"task", "stand"}, {"seed", "0"}}, {}}};
  plain.summaries = {Summary("stand", "shaped", 1, false, 1, 1, 1)};
  EXPECT_TRUE(Robustness(plain).empty());
  // Friction at two magnitudes, the pushes' unperturbed runs alone: only friction is compared.
  input = RobustnessInput();
  input.runs.resize(7);
  input.summaries.resize(7);
  const auto tables = Robustness(input);
  ASSERT_EQ(tables.size(), 1u);
  EXPECT_EQ(tables[0].perturbation, "friction");
  EXPECT_EQ(ReportMarkdown(input, {}).find("### push"), std::string::npos);
}

TEST(EvalReport, AnAxisOverAPlainScenarioIsLabelledByTaskAndClock) {
  ReportInput input;
  for (const char* friction : {"0.5", "1"}) {
    input.runs.push_back({std::string("plant.friction") + friction,
                          {{"plant.friction", friction}, {"cost", "hb"}},
                          {},
                          "",
                          {{"plant.friction", "plant.friction", friction}}});
    nlohmann::json s = Summary("stand", "hb", 10, false, 1, 1, 1);
    s["clock"] = "realtime";
    input.summaries.push_back(s);
  }
  const auto tables = Robustness(input);
  ASSERT_EQ(tables.size(), 1u);
  EXPECT_EQ(tables[0].figure, "robustness_plant.friction.png");
  ASSERT_EQ(tables[0].lines.size(), 1u);
  EXPECT_EQ(tables[0].lines[0].line, "stand realtime cost=hb");
  EXPECT_EQ(tables[0].lines[0].points.size(), 2u);
}

// Runs on state_source: estimator get an Estimation section, in the units of its header, and the
// first trace of each task goes to the plot's data; runs on the truth get neither.
TEST(EvalReport, EstimationErrorsGetATableAndTheirTracesThePlotData) {
  ReportInput input;
  input.campaign_name = "estimation";
  for (const char* task : {"walk", "walk", "stand"}) {
    input.runs.push_back({std::string(task) + std::to_string(input.runs.size()),
                          {{"task", task}, {"cost", "shaped"}},
                          {}});
  }
  nlohmann::json estimated = Summary("walk", "shaped", 900, false, 1, 1, 1);
  estimated["seed"] = 4;
  estimated["estimation_error"] = {{"matched", 1000},
                                   {"base_position_m", {{"rms", 0.0123}, {"max", 0.05}}},
                                   {"base_height_m", {{"rms", 0.004}, {"max", 0.01}}},
                                   {"orientation_deg", {{"rms", 0.5}, {"max", 1.25}}},
                                   {"base_linear_velocity_mps", {{"rms", 0.032}, {"max", 0.2}}},
                                   {"base_angular_velocity_radps", {{"rms", 0.01}, {"max", 0.1}}},
                                   {"joint_velocity_radps", {{"rms", 0.002}, {"max", 0.01}}}};
  input.summaries = {estimated, estimated, Summary("stand", "shaped", 950, false, 1, 1, 1)};
  const nlohmann::json trace = {{"time", {0.0, 0.02}}, {"height_true", {0.98, 0.97}}};
  input.estimation_traces = {trace, trace, nullptr};
  const auto rows = EstimationRows(input);
  ASSERT_EQ(rows.size(), 2u);  // the stand run is on the truth
  EXPECT_EQ(rows[0], (std::vector<std::string>{"walk0", "walk", "ilqg/shaped", "4", "1000", "1.23",
                                               "5.00", "0.40", "0.50", "1.25", "0.032", "0.200",
                                               "0.010", "0.100", "0.002"}));
  const std::string md = ReportMarkdown(input, {"estimation.png"});
  EXPECT_NE(md.find("## Estimation — the planner's state estimate against the sim's truth"),
            std::string::npos)
      << md;
  EXPECT_NE(md.find("| walk0 | walk | ilqg/shaped | 4 | 1000 | 1.23 | 5.00 | 0.40 |"),
            std::string::npos)
      << md;
  EXPECT_NE(md.find("](estimation.png)"), std::string::npos) << md;
  const nlohmann::json data = ReportData(input);
  ASSERT_EQ(data["estimation"].size(), 1u);  // one per task: the first walk run's
  EXPECT_EQ(data["estimation"][0]["run"], "walk0");
  EXPECT_EQ(data["estimation"][0]["trace"], trace);

  input.summaries[0].erase("estimation_error");
  input.summaries[1].erase("estimation_error");
  EXPECT_EQ(ReportMarkdown(input, {}).find("## Estimation"), std::string::npos);
}

}  // namespace
}  // namespace hbmpc::launcher
