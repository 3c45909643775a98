// Scenario files: every mistake is an error naming the file, the key and what is allowed.

#include "scenario/scenario.h"

#include <gtest/gtest.h>

#include <array>
#include <filesystem>
#include <fstream>

#include "disturbances/spec_json.h"
#include "model/model.h"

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

TEST(Scenario, StateSourceIsTruthOrEstimatorAndWrittenBack) {
  EXPECT_EQ(LoadScenario(Write("task: stand\n")).state_source, "truth");
  const Scenario s = LoadScenario(Write("task: walk\nstate_source: estimator\n"));
  EXPECT_EQ(s.state_source, "estimator");
  EXPECT_NE(ToYaml(s).find("state_source: estimator\n"), std::string::npos) << ToYaml(s);
  EXPECT_EQ(LoadScenario(Write(ToYaml(s))).state_source, "estimator");
  EXPECT_EQ(LoadScenario(Write("task: walk\n"), {"state_source=estimator"}).state_source,
            "estimator");
  const std::string bad = ErrorOf("task: stand\nstate_source: kalman\n");
  EXPECT_NE(bad.find("key 'state_source': 'kalman' is not one of truth | estimator"),
            std::string::npos)
      << bad;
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

TEST(Scenario, DisturbancesLoadMergeThroughBaseAndSetAndWriteBack) {
  const std::string base = Write(
      "task: stand\nrandom_pushes: {every: [4, 8], impulse: 20, duration: 0.1}\n"
      "velocity_kicks: {every: [15, 15], max_dv_xy: 1}\n");
  const std::string name = std::filesystem::path(base).filename().string();
  const Scenario s =
      LoadScenario(Write("base: " + name + "\npushes: [{at: 6, force: [0, 150, 0]}]\n"),
                   {"random_pushes.impulse=30", "random_pushes.start=2", "velocity_kicks=~"});
  ASSERT_EQ(s.disturbances.pushes.size(), 1u);
  EXPECT_EQ(s.disturbances.pushes[0].at, 6);
  EXPECT_EQ(s.disturbances.pushes[0].body, "pelvis");  // the default
  EXPECT_EQ(s.disturbances.pushes[0].duration, 0.1);
  ASSERT_TRUE(s.disturbances.random_pushes.has_value());
  EXPECT_EQ(s.disturbances.random_pushes->every.lo, 4);  // the base's, kept
  EXPECT_EQ(s.disturbances.random_pushes->every.hi, 8);
  EXPECT_EQ(s.disturbances.random_pushes->impulse, 30);  // the --set's
  EXPECT_EQ(s.disturbances.random_pushes->start, 2);
  EXPECT_FALSE(s.disturbances.velocity_kicks.has_value()) << "null drops the section";

  // The resolved YAML loads back to the same disturbances; a nominal one to none.
  const Scenario again = LoadScenario(Write(ToYaml(s)));
  EXPECT_EQ(disturbances::Describe(again.disturbances), disturbances::Describe(s.disturbances));
  EXPECT_EQ(ToYaml(again), ToYaml(s));
  EXPECT_TRUE(
      LoadScenario(Write(ToYaml(LoadScenario(Write("task: stand\n"))))).disturbances.IsEmpty());
  // pushes is replaced whole by --set.
  const Scenario other = LoadScenario(Write(ToYaml(s)), {"pushes=[]"});
  EXPECT_TRUE(other.disturbances.pushes.empty());

  // Errors name the file (or the --set) and the key.
  const std::string zero =
      ErrorOf("task: stand\npushes: [{at: 1, force: [1, 0, 0], duration: 0}]\n");
  EXPECT_NE(zero.find(": key 'pushes[0].duration': got 0; allowed: (0, inf) s"), std::string::npos)
      << zero;
  const std::string missing = ErrorOf("task: stand\n", {"random_pushes.impulse=20"});
  EXPECT_NE(missing.find("--set random_pushes.impulse=20: key 'random_pushes.every': missing"),
            std::string::npos)
      << missing;
  const std::string dotted = ErrorOf("task: stand\n", {"pushes.at=1"});
  EXPECT_NE(dotted.find("pushes is a list: set it whole"), std::string::npos) << dotted;
  const std::string unknown = ErrorOf(
      "task: stand\nrandom_pushes: {every: [4, 8], impulse: 2, "
      "angle: 0}\n");
  EXPECT_NE(unknown.find("key 'random_pushes.angle': unknown key"), std::string::npos) << unknown;

  // Bodies are checked against the scene.
  const model::ModelPtr stand = model::LoadModel(model::ResolveScene("stand"));
  try {
    CheckDisturbancesFitScene(
        LoadScenario(Write("task: stand\npushes: [{at: 1, body: tail, force: [1, 0, 0]}]\n")),
        stand.get());
    ADD_FAILURE() << "a push on a body the scene does not have was accepted";
  } catch (const ScenarioError& e) {
    EXPECT_NE(std::string(e.what()).find("key 'pushes[0].body': 'tail' is not a body"),
              std::string::npos)
        << e.what();
  }
}

// sensor_noise: off | default | a map over the defaults (or over the value so far), through base
// and --set; written back only when set, since absent means no sensor messages.
TEST(Scenario, SensorNoiseLoadsMergesAndWritesBack) {
  EXPECT_FALSE(LoadScenario(Write("task: stand\n")).sensor_noise.has_value());
  EXPECT_EQ(ToYaml(LoadScenario(Write("task: stand\n"))).find("sensor_noise"), std::string::npos);
  EXPECT_EQ(LoadScenario(Write("task: stand\nsensor_noise: off\n")).sensor_noise,
            sensors::NoiseSpec::Off());
  EXPECT_EQ(LoadScenario(Write("task: stand\nsensor_noise: default\n")).sensor_noise,
            sensors::NoiseSpec{});
  const std::string base = Write("task: stand\nsensor_noise: off\n");
  const std::string name = std::filesystem::path(base).filename().string();
  // A map changes the keys it names of the base's off; --set goes on from there.
  const Scenario s =
      LoadScenario(Write("base: " + name + "\nsensor_noise: {drop_probability: 0.1}\n"),
                   {"sensor_noise.encoder_resolution=0.001"});
  sensors::NoiseSpec expected = sensors::NoiseSpec::Off();
  expected.drop_probability = 0.1;
  expected.encoder_resolution = 0.001;
  ASSERT_TRUE(s.sensor_noise.has_value());
  EXPECT_EQ(*s.sensor_noise, expected);
  // Without a base value a map overrides the defaults.
  sensors::NoiseSpec defaults_but;
  defaults_but.gyro_bias_sigma = 0;
  EXPECT_EQ(LoadScenario(Write("task: stand\n"), {"sensor_noise.gyro_bias_sigma=0"}).sensor_noise,
            defaults_but);
  const Scenario again = LoadScenario(Write(ToYaml(s)));
  EXPECT_EQ(again.sensor_noise, s.sensor_noise);
  EXPECT_EQ(ToYaml(again), ToYaml(s));
  EXPECT_FALSE(LoadScenario(Write(ToYaml(s)), {"sensor_noise=~"}).sensor_noise.has_value());

  const std::string range = ErrorOf("task: stand\nsensor_noise: {drop_probability: 1}\n");
  EXPECT_NE(range.find(": key 'sensor_noise.drop_probability': 1 is outside [0, 0.99] per "
                       "message"),
            std::string::npos)
      << range;
  const std::string preset = ErrorOf("task: stand\n", {"sensor_noise=loud"});
  EXPECT_NE(preset.find("--set sensor_noise=loud: key 'sensor_noise': expected off, default or a "
                        "map of keys overriding the defaults"),
            std::string::npos)
      << preset;
}

TEST(Scenario, PlantAndItsRangesLoadMergeThroughBaseAndSetAndWriteBack) {
  const std::string base = Write(
      "task: walk\nplant: {friction: 0.5, payload: {body: torso_link, mass: 5, pos: [0, 0, "
      "0.1]}}\n");
  const std::string name = std::filesystem::path(base).filename().string();
  const Scenario s = LoadScenario(
      Write("base: " + name +
            "\nplant: {mass_scale: 1.1}\n"
            "plant_randomization: {friction: [0.4, 0.8], servo_gain_scale: {arms: [0.8, 1]}}\n"),
      {"plant.payload.mass=7", "plant.servo_gain_scale.legs=0.9",
       "plant_randomization.payload.body=pelvis", "plant_randomization.payload.mass=[1, 2]"});
  ASSERT_TRUE(s.plant.friction.has_value());
  EXPECT_EQ(*s.plant.friction, 0.5);  // the base's, kept: a section changes what it names
  ASSERT_TRUE(s.plant.payload.has_value());
  EXPECT_EQ(s.plant.payload->body, "torso_link");
  EXPECT_EQ(s.plant.payload->mass, 7);  // the --set, on the base's payload
  EXPECT_EQ(s.plant.payload->pos, (std::array<double, 3>{0, 0, 0.1}));
  EXPECT_EQ(s.plant.mass_scale, 1.1);
  EXPECT_EQ(s.plant.servo_gain_scale, (std::map<std::string, double>{{"legs", 0.9}}));
  ASSERT_TRUE(s.plant_randomization.friction.has_value());
  EXPECT_EQ(s.plant_randomization.friction->lo, 0.4);
  EXPECT_EQ(s.plant_randomization.friction->hi, 0.8);
  // Two consecutive --set make one payload (the body alone would be refused: no mass).
  ASSERT_TRUE(s.plant_randomization.payload_body.has_value());
  EXPECT_EQ(*s.plant_randomization.payload_body, "pelvis");
  ASSERT_TRUE(s.plant_randomization.payload_mass.has_value());
  EXPECT_EQ(s.plant_randomization.payload_mass->hi, 2);
  EXPECT_EQ(s.plant_randomization.servo_gain_scale.at("arms").lo, 0.8);

  // The resolved YAML loads back to the same plant and ranges.
  const Scenario again = LoadScenario(Write(ToYaml(s)));
  EXPECT_EQ(plant::Describe(again.plant), plant::Describe(s.plant));
  EXPECT_EQ(plant::Describe(again.plant_randomization), plant::Describe(s.plant_randomization));
  EXPECT_EQ(ToYaml(again), ToYaml(s));
  // A nominal scenario writes every key at the shipped scene's value, and reads back nominal.
  const Scenario nominal = LoadScenario(Write(ToYaml(LoadScenario(Write("task: stand\n")))));
  EXPECT_TRUE(nominal.plant.IsDefault());
  EXPECT_TRUE(nominal.plant_randomization.IsEmpty());
  // null drops a key, or the whole section.
  EXPECT_FALSE(LoadScenario(Write(ToYaml(s)), {"plant.friction=~"}).plant.friction.has_value());
  EXPECT_TRUE(LoadScenario(Write(ToYaml(s)), {"plant=~"}).plant.IsDefault());

  // The run's drawn plant: the ranges' draw from the seed on top of the fixed keys (plant::Draw).
  const plant::PlantSpec drawn = DrawnPlant(s);
  EXPECT_EQ(plant::Describe(drawn),
            plant::Describe(plant::Draw(s.plant_randomization, 0, s.plant)));
  ASSERT_TRUE(drawn.friction.has_value());
  EXPECT_GE(*drawn.friction, 0.4);
  EXPECT_LT(*drawn.friction, 0.8);
  EXPECT_EQ(drawn.mass_scale, 1.1);
  EXPECT_NE(*DrawnPlant(LoadScenario(Write(ToYaml(s)), {"seed=1"})).friction, *drawn.friction);
}

TEST(Scenario, BadPlantValuesNameTheFileAndTheKeyAndTheAllowedRange) {
  const std::string negative = ErrorOf("task: stand\nplant: {friction: -0.1}\n");
  EXPECT_NE(negative.find(".yaml: key 'plant.friction': got -0.1; allowed: [1e-05, inf)"),
            std::string::npos)
      << negative;
  const std::string zero = ErrorOf("task: stand\n", {"plant.mass_scale=0"});
  EXPECT_NE(zero.find("--set plant.mass_scale=0: key 'plant.mass_scale': got 0; allowed: (0, inf)"),
            std::string::npos)
      << zero;
  const std::string mass = ErrorOf("task: stand\nplant: {payload: {body: pelvis, mass: -1}}\n");
  EXPECT_NE(mass.find("key 'plant.payload.mass': got -1"), std::string::npos) << mass;
  const std::string unknown = ErrorOf("task: stand\nplant: {frictoin: 0.5}\n");
  EXPECT_NE(unknown.find("key 'plant.frictoin': unknown key; allowed: friction"), std::string::npos)
      << unknown;
  const std::string reversed =
      ErrorOf("task: stand\nplant_randomization: {friction: [0.9, 0.5]}\n");
  EXPECT_NE(reversed.find("key 'plant_randomization.friction': got [0.9, 0.5]; lo must be <= hi"),
            std::string::npos)
      << reversed;
  const std::string scalar = ErrorOf("task: stand\nplant: 0.5\n");
  EXPECT_NE(scalar.find("key 'plant': expected a map of key: value"), std::string::npos) << scalar;
  const std::string overlap = ErrorOf(
      "task: stand\nplant: {servo_gain_scale: {legs: 0.9}}\n"
      "plant_randomization: {servo_gain_scale: {knees: [0.8, 1]}}\n");
  EXPECT_NE(overlap.find("key 'plant_randomization.servo_gain_scale': groups 'knees' and 'legs' "
                         "both contain actuator"),
            std::string::npos)
      << overlap;
  const std::string body_alone = ErrorOf("task: stand\n", {"plant.payload.body=torso_link"});
  EXPECT_NE(body_alone.find("key 'plant.payload.mass': missing"), std::string::npos) << body_alone;
}

TEST(Scenario, APlantThatDoesNotFitTheSceneIsRefusedNamingTheKey) {
  const model::ModelPtr stand = model::LoadModel(model::ResolveScene("stand"));
  auto error = [&](const std::string& yaml) -> std::string {
    try {
      CheckPlantFitsScene(LoadScenario(Write(yaml)), stand.get());
    } catch (const ScenarioError& e) {
      return e.what();
    }
    return "";
  };
  EXPECT_EQ(error("task: stand\nplant: {friction: 0.5, payload: {body: torso_link, mass: 5}}\n"),
            "");
  const std::string body = error("task: stand\nplant: {payload: {body: box, mass: 5}}\n");
  EXPECT_NE(body.find(".yaml: key 'plant.payload.body': 'box' is not a body of the robot; allowed: "
                      "pelvis"),
            std::string::npos)
      << body;
  const std::string ranged =
      error("task: stand\nplant_randomization: {payload: {body: head, mass: [0, 1]}}\n");
  EXPECT_NE(ranged.find("key 'plant_randomization.payload.body': 'head'"), std::string::npos)
      << ranged;
  const std::string box = error("task: stand\nplant: {push_box_mass: 2}\n");
  EXPECT_NE(box.find("key 'plant.push_box_mass'"), std::string::npos) << box;
}

// planner_model: takes the plant keys but is the planner's alone: it never touches the plant, it
// merges through --set like plant:, it writes back, and its errors name its own key.
TEST(Scenario, PlannerModelIsItsOwnSectionNeverThePlant) {
  const Scenario s = LoadScenario(Write("task: walk\nplanner_model: {friction: 0.5}\n"),
                                  {"planner_model.mass_scale=1.1"});
  ASSERT_TRUE(s.planner_model.friction.has_value());
  EXPECT_EQ(*s.planner_model.friction, 0.5);
  EXPECT_EQ(s.planner_model.mass_scale, 1.1);
  EXPECT_TRUE(s.plant.IsDefault());
  EXPECT_TRUE(s.plant_randomization.IsEmpty());
  EXPECT_TRUE(DrawnPlant(s).IsDefault());
  const Scenario again = LoadScenario(Write(ToYaml(s)));
  EXPECT_EQ(plant::Describe(again.planner_model), plant::Describe(s.planner_model));
  EXPECT_TRUE(LoadScenario(Write(ToYaml(s)), {"planner_model=~"}).planner_model.IsDefault());
  EXPECT_TRUE(LoadScenario(Write("task: walk\n")).planner_model.IsDefault());

  const std::string negative = ErrorOf("task: walk\nplanner_model: {friction: -1}\n");
  EXPECT_NE(negative.find("key 'planner_model.friction': got -1; allowed: [1e-05, inf)"),
            std::string::npos)
      << negative;
  const model::ModelPtr walk = model::LoadModel(model::ResolveScene("walk"));
  try {
    CheckPlantFitsScene(LoadScenario(Write("task: walk\nplanner_model: {push_box_mass: 1}\n")),
                        walk.get());
    ADD_FAILURE() << "a push box mass on the Walk scene was accepted";
  } catch (const ScenarioError& e) {
    EXPECT_NE(std::string(e.what()).find("key 'planner_model.push_box_mass'"), std::string::npos)
        << e.what();
  }
}

TEST(Scenario, RealtimeResourcesForAllOrPerProcessThroughSetAndWrittenBack) {
  using realtime_resources::Priority;
  const Scenario none = LoadScenario(Write("task: walk\n"));
  EXPECT_TRUE(none.realtime_resources.IsDefault());
  EXPECT_EQ(none.plan_budget_ms, 0);

  const std::string path = Write(R"(
task: walk
clock: realtime
realtime_resources:
  priority: fifo:50
  cpus: {sim: 0}
  lock_memory: {planner: true}
plan_budget_ms: 30
)");
  Scenario s = LoadScenario(
      path, {"realtime_resources.priority.sim=fifo:60", "realtime_resources.cpus.planner=0-1"});
  const RealtimeResources& r = s.realtime_resources;
  EXPECT_EQ(r.sim.priority, (Priority{Priority::Kind::kFifo, 60}));
  EXPECT_EQ(r.planner.priority, (Priority{Priority::Kind::kFifo, 50}));
  EXPECT_EQ(r.task_manager.priority, (Priority{Priority::Kind::kFifo, 50}));
  EXPECT_EQ(r.sim.cpus, std::vector<int>{0});
  EXPECT_EQ(r.planner.cpus, (std::vector<int>{0, 1}));
  EXPECT_TRUE(r.task_manager.cpus.empty());
  EXPECT_FALSE(r.sim.lock_memory);
  EXPECT_TRUE(r.planner.lock_memory);
  EXPECT_EQ(s.plan_budget_ms, 30);

  // ToYaml writes every process's request, and reads back to the same.
  const Scenario again = LoadScenario(Write(ToYaml(s)));
  EXPECT_EQ(again.realtime_resources.sim.priority, r.sim.priority);
  EXPECT_EQ(again.realtime_resources.task_manager.priority, r.task_manager.priority);
  EXPECT_EQ(again.realtime_resources.sim.cpus, r.sim.cpus);
  EXPECT_EQ(again.realtime_resources.planner.cpus, r.planner.cpus);
  EXPECT_TRUE(again.realtime_resources.task_manager.cpus.empty());
  EXPECT_EQ(again.realtime_resources.planner.lock_memory, true);
  EXPECT_EQ(again.realtime_resources.sim.lock_memory, false);
  EXPECT_EQ(again.plan_budget_ms, 30);
  EXPECT_EQ(ToYaml(again), ToYaml(s));
}

TEST(Scenario, ACpuThisMachineLacksIsRefusedAtRunTimeNotOnLoad) {
  const Scenario s =
      LoadScenario(Write("task: walk\nrealtime_resources: {cpus: {planner: 1023}}\n"));
  EXPECT_EQ(s.realtime_resources.planner.cpus, std::vector<int>{1023});
  try {
    CheckCpusFitThisMachine(s);
    ADD_FAILURE() << "CPU 1023 taken";
  } catch (const ScenarioError& e) {
    EXPECT_NE(std::string(e.what()).find(
                  "key 'realtime_resources.cpus.planner': CPU 1023 is not in this process's "
                  "allowed set"),
              std::string::npos)
        << e.what();
  }
  CheckCpusFitThisMachine(LoadScenario(Write("task: walk\nrealtime_resources: {cpus: 0}\n")));
}

TEST(Scenario, BadRealtimeResourcesNameTheKey) {
  EXPECT_NE(ErrorOf("task: walk\nrealtime_resources: {priority: rr:5}\n")
                .find("key 'realtime_resources.priority': 'rr:5' is not a priority"),
            std::string::npos);
  EXPECT_NE(ErrorOf("task: walk\nrealtime_resources: {cpu: 0}\n")
                .find("key 'realtime_resources.cpu': unknown key (allowed: priority, cpus, "
                      "lock_memory)"),
            std::string::npos);
  EXPECT_NE(ErrorOf("task: walk\nrealtime_resources: fifo:50\n")
                .find("key 'realtime_resources': expected a map of priority"),
            std::string::npos);
  EXPECT_NE(ErrorOf("task: walk\n", {"realtime_resources.cpus.sim=0-x"})
                .find("--set realtime_resources.cpus.sim=0-x: key 'realtime_resources.cpus.sim': "
                      "'0-x' is not a CPU list"),
            std::string::npos);
  EXPECT_NE(ErrorOf("task: walk\nclock: realtime\nplan_budget_ms: -1\n")
                .find("key 'plan_budget_ms': -1 is outside [0, 10000] ms"),
            std::string::npos);
  EXPECT_NE(ErrorOf("task: walk\nplanner: scripted\nclock: realtime\nplan_budget_ms: 5\n")
                .find("needs clock realtime and planner ilqg or sampling (got clock realtime, "
                      "planner scripted)"),
            std::string::npos);
}

TEST(Scenario, ShippedScenariosLoad) {
  for (const auto& entry : std::filesystem::directory_iterator(HBMPC_SCENARIOS_DIR)) {
    if (entry.path().extension() != ".yaml") continue;
    EXPECT_NO_THROW(LoadScenario(entry.path().string())) << entry.path();
  }
}

}  // namespace
}  // namespace hbmpc::scenario
