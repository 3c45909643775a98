// What `hbmpc run` tells each process, from the scenario alone (launcher/run_commands.h): every
// command line written out by hand, so that a flag lost or changed in the rewrite of RunScenario
// (or later) fails here before any process starts.

#include "launcher/run_commands.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace hbmpc::launcher {
namespace {

using Argv = std::vector<std::string>;

RunOptions Options() {
  RunOptions o;
  o.out_dir = "/runs/a";
  o.bin_dir = "/bin";
  o.lcm_url = "udpm://239.255.76.67:7701?ttl=0";
  o.git_commit = "abc123";
  return o;
}

// Walk with the defaults of scenario/scenario.h's Scenario, as LoadScenario resolves them.
scenario::Scenario Walk() {
  scenario::Scenario s;
  s.source = "walk.yaml";
  s.task = "walk";
  s.scene = "walk";
  return s;
}

constexpr double kTimestep = 0.002;  // the H1 scenes'

TEST(RunFiles, AreAllInTheOutputFolder) {
  const RunFiles f("/runs/a");
  EXPECT_EQ(f.logs, "/runs/a/logs");
  EXPECT_EQ(f.scenario_yaml, "/runs/a/scenario.yaml");
  EXPECT_EQ(f.summary, "/runs/a/summary.json");
  EXPECT_EQ(f.checkpoint, "/runs/a/checkpoint.json");
  EXPECT_EQ(f.sim_summary, "/runs/a/sim_summary.json");
  EXPECT_EQ(f.recording, "/runs/a/run.lcmlog");
  EXPECT_EQ(f.recorder_stats, "/runs/a/logger_stats.json");
  EXPECT_EQ(f.estimation_trace, "/runs/a/estimation_trace.json");
}

TEST(FlagNumber, KeepsEveryDigitOfTheDouble) {
  EXPECT_EQ(FlagNumber(1.0), "1");
  EXPECT_EQ(FlagNumber(0.01), "0.01");
  EXPECT_EQ(FlagNumber(0.35), "0.34999999999999998");  // 17 digits: reads back to the same double
  EXPECT_EQ(std::stod(FlagNumber(0.1 + 0.2)), 0.1 + 0.2);
}

TEST(ResolveCadence, LockstepPublishesAtTheRewardCadenceRealtimeEveryStep) {
  scenario::Scenario s = Walk();
  // HumanoidBench: a reward every 10 physics steps of 2 ms.
  EXPECT_EQ(ResolveCadence(s, kTimestep).physics_steps_per_reward, 10);
  EXPECT_EQ(ResolveCadence(s, kTimestep).publish_every, 10);
  s.clock = "realtime";
  EXPECT_EQ(ResolveCadence(s, kTimestep).publish_every, 1);
  s.publish_every = 5;
  EXPECT_EQ(ResolveCadence(s, kTimestep).publish_every, 5);
}

TEST(ResolveCadence, RefusesAPublishCadenceThatDoesNotDivideTheRewardCadence) {
  scenario::Scenario s = Walk();
  s.publish_every = 3;
  try {
    ResolveCadence(s, kTimestep);
    FAIL() << "publish_every 3 of a 10-step cadence was accepted";
  } catch (const scenario::ScenarioError& e) {
    EXPECT_STREQ(e.what(),
                 "walk.yaml: key 'publish_every': 3 does not divide the reward cadence of 10 "
                 "physics steps (the task manager scores every state at a multiple of it)");
  }
}

TEST(ResolveCadence, RefusesAPlanDelayOutsideLockstepMpc) {
  scenario::Scenario s = Walk();
  s.plan_delay_steps = 4;
  EXPECT_NO_THROW(ResolveCadence(s, kTimestep));
  s.planner = "scripted";
  EXPECT_THROW(ResolveCadence(s, kTimestep), scenario::ScenarioError);
  s.planner = "ilqg";
  s.clock = "realtime";
  EXPECT_THROW(ResolveCadence(s, kTimestep), scenario::ScenarioError);
}

// The plant goes to the sim alone, as plant::Describe's JSON (every key; null and 1 are the
// shipped scene's); the planner's command line is the nominal one, so it plans on the shipped
// scene. Without a plant the sim gets no plant flag (LockstepIlqgWithTheDefaults).
TEST(EpisodeCommands, ThePlantAndItsRangesGoToTheSimOnly) {
  scenario::Scenario s = Walk();
  const RunFiles f("/runs/a");
  const Argv nominal_planner =
      MakeEpisodeCommands(s, Options(), f, ResolveCadence(s, kTimestep)).services[0].argv;
  const Argv nominal_sim =
      MakeEpisodeCommands(s, Options(), f, ResolveCadence(s, kTimestep)).services[1].argv;
  s.plant.friction = 0.5;
  s.plant.payload = plant::Payload{"torso_link", 5.0, {0, 0, 0}};
  s.plant_randomization.mass_scale = plant::Range{0.9, 1.1};
  const EpisodeCommands e = MakeEpisodeCommands(s, Options(), f, ResolveCadence(s, kTimestep));
  EXPECT_EQ(e.services[0].argv, nominal_planner);
  Argv sim = nominal_sim;
  sim.insert(
      sim.end(),
      {"--plant",
       "{\"armature_scale\":1.0,\"friction\":0.5,\"joint_damping_scale\":1.0,\"mass_scale\":1.0,"
       "\"payload\":{\"body\":\"torso_link\",\"mass\":5.0,\"pos\":[0.0,0.0,0.0]},"
       "\"push_box_friction\":null,\"push_box_mass\":null,\"servo_gain_scale\":{}}",
       "--plant-randomization",
       "{\"armature_scale\":null,\"friction\":null,\"joint_damping_scale\":null,"
       "\"mass_scale\":[0.9,1.1],\"payload\":null,\"push_box_friction\":null,"
       "\"push_box_mass\":null,\"servo_gain_scale\":{}}"});
  EXPECT_EQ(e.services[1].argv, sim);
  for (const std::string& arg : e.task_manager.argv) {
    EXPECT_EQ(arg.find("plant"), std::string::npos) << arg;
  }
}

// planner_model: goes to the planner (and to its configuration check) alone; the sim keeps the
// shipped scene.
TEST(EpisodeCommands, ThePlannerModelGoesToThePlannerOnly) {
  scenario::Scenario s = Walk();
  const RunFiles f("/runs/a");
  const EpisodeCommands nominal =
      MakeEpisodeCommands(s, Options(), f, ResolveCadence(s, kTimestep));
  const Argv nominal_check = CheckConfigCommand(s, Options());
  s.planner_model.friction = 0.5;
  const EpisodeCommands e = MakeEpisodeCommands(s, Options(), f, ResolveCadence(s, kTimestep));
  const std::string spec =
      "{\"armature_scale\":1.0,\"friction\":0.5,\"joint_damping_scale\":1.0,\"mass_scale\":1.0,"
      "\"payload\":null,\"push_box_friction\":null,\"push_box_mass\":null,"
      "\"servo_gain_scale\":{}}";
  Argv planner = nominal.services[0].argv;
  planner.insert(planner.end(), {"--planner-model", spec});
  EXPECT_EQ(e.services[0].argv, planner);
  EXPECT_EQ(e.services[1].argv, nominal.services[1].argv);
  Argv check = nominal_check;
  check.insert(check.end(), {"--planner-model", spec});
  EXPECT_EQ(CheckConfigCommand(s, Options()), check);
}

// Each realtime process gets its own --priority, --cpus and --lock-memory, after its other flags,
// and only what it asks for; the planner its --plan-budget-ms.
TEST(EpisodeCommands, EachProcessGetsItsOwnRealtimeResources) {
  using realtime_resources::Priority;
  scenario::Scenario s = Walk();
  s.clock = "realtime";
  const RunFiles f("/runs/a");
  const EpisodeCommands nominal =
      MakeEpisodeCommands(s, Options(), f, ResolveCadence(s, kTimestep));
  s.realtime_resources.sim = {Priority{Priority::Kind::kFifo, 60}, {0}, false};
  s.realtime_resources.planner = {Priority{Priority::Kind::kFifo, 50}, {}, true};
  s.realtime_resources.task_manager = {Priority{Priority::Kind::kNice, -5}, {0, 1}, false};
  s.plan_budget_ms = 30;
  const EpisodeCommands e = MakeEpisodeCommands(s, Options(), f, ResolveCadence(s, kTimestep));
  Argv planner = nominal.services[0].argv;
  planner.insert(planner.end(),
                 {"--priority", "fifo:50", "--lock-memory", "--plan-budget-ms", "30"});
  EXPECT_EQ(e.services[0].argv, planner);
  Argv sim = nominal.services[1].argv;
  sim.insert(sim.end(), {"--priority", "fifo:60", "--cpus", "0"});
  EXPECT_EQ(e.services[1].argv, sim);
  Argv manager = nominal.task_manager.argv;
  manager.insert(manager.end(), {"--priority", "nice:-5", "--cpus", "0-1"});
  EXPECT_EQ(e.task_manager.argv, manager);
}

// Disturbances go to the sim alone, as disturbances::Describe's JSON; without any the sim gets
// no flag, so that a nominal run's sim is what it always was.
TEST(EpisodeCommands, DisturbancesGoToTheSimOnly) {
  scenario::Scenario s = Walk();
  const RunFiles f("/runs/a");
  const EpisodeCommands nominal =
      MakeEpisodeCommands(s, Options(), f, ResolveCadence(s, kTimestep));
  for (const std::string& arg : nominal.services[1].argv) EXPECT_NE(arg, "--disturbances");
  s.disturbances.random_pushes =
      disturbances::RandomPushes{.every = {4, 8}, .impulse = 20, .duration = 0.1};
  const EpisodeCommands e = MakeEpisodeCommands(s, Options(), f, ResolveCadence(s, kTimestep));
  EXPECT_EQ(e.services[0].argv, nominal.services[0].argv);
  Argv sim = nominal.services[1].argv;
  sim.insert(sim.end(),
             {"--disturbances",
              "{\"pushes\":[],\"random_pushes\":{\"body\":\"pelvis\",\"duration\":0.1,"
              "\"every\":[4.0,8.0],\"impulse\":20.0,\"start\":0.0},\"velocity_kicks\":null}"});
  EXPECT_EQ(e.services[1].argv, sim);
  EXPECT_EQ(e.task_manager.argv, nominal.task_manager.argv);
}

// sensor_noise: the sim publishes sensors, with every noise value; without the key it gets no
// flag, so that a run without sensors is what it always was.
TEST(EpisodeCommands, SensorNoiseGoesToTheSimOnly) {
  scenario::Scenario s = Walk();
  const RunFiles f("/runs/a");
  const EpisodeCommands nominal =
      MakeEpisodeCommands(s, Options(), f, ResolveCadence(s, kTimestep));
  for (const std::string& arg : nominal.services[1].argv) {
    EXPECT_NE(arg, "--publish-sensors");
    EXPECT_NE(arg, "--sensor-noise");
  }
  s.sensor_noise = sensors::NoiseSpec::Off();
  s.sensor_noise->drop_probability = 0.25;
  const EpisodeCommands e = MakeEpisodeCommands(s, Options(), f, ResolveCadence(s, kTimestep));
  EXPECT_EQ(e.services[0].argv, nominal.services[0].argv);
  Argv sim = nominal.services[1].argv;
  sim.insert(sim.end(),
             {"--publish-sensors", "--sensor-noise",
              "{\"accel_bias_sigma\":0.0,\"accel_bias_walk\":0.0,\"accel_noise_density\":0.0,"
              "\"drop_probability\":0.25,\"encoder_resolution\":0.0,\"encoder_velocity_noise\":"
              "0.0,\"gyro_bias_sigma\":0.0,\"gyro_bias_walk\":0.0,\"gyro_noise_density\":0.0,"
              "\"orientation_tilt_noise\":0.0,\"orientation_yaw_drift\":0.0}"});
  EXPECT_EQ(e.services[1].argv, sim);
  EXPECT_EQ(e.task_manager.argv, nominal.task_manager.argv);
}

// scenario.yaml (what the logger stores as the run's metadata) ends with the drawn plant as a
// comment, so that it still loads as the scenario; a nominal run's is ToYaml alone.
TEST(ScenarioFileText, EndsWithThePlantTheSimDrawsForTheSeed) {
  scenario::Scenario s = Walk();
  EXPECT_EQ(ScenarioFileText(s), scenario::ToYaml(s));
  s.seed = 7;
  s.plant.friction = 0.5;
  s.plant_randomization.mass_scale = plant::Range{0.9, 1.1};
  const std::string text = ScenarioFileText(s);
  ASSERT_EQ(text.rfind(scenario::ToYaml(s), 0), 0u) << text;
  const std::string tag = "# plant_drawn: ";
  const size_t at = text.find(tag);
  ASSERT_NE(at, std::string::npos) << text;
  const nlohmann::json drawn = nlohmann::json::parse(text.substr(at + tag.size()));
  EXPECT_EQ(drawn, plant::Describe(plant::Draw(s.plant_randomization, 7, s.plant)));
  EXPECT_EQ(drawn["friction"], 0.5);
  EXPECT_GE(drawn["mass_scale"].get<double>(), 0.9);
  EXPECT_LT(drawn["mass_scale"].get<double>(), 1.1);
  EXPECT_NE(drawn["mass_scale"].get<double>(), 1.0);
}

TEST(EpisodeCommands, LockstepIlqgWithTheDefaults) {
  const scenario::Scenario s = Walk();
  const RunFiles f("/runs/a");
  const EpisodeCommands e = MakeEpisodeCommands(s, Options(), f, ResolveCadence(s, kTimestep));
  ASSERT_EQ(e.services.size(), 2u);
  const ChildCommand& planner = e.services[0];
  EXPECT_EQ(planner.name, "mpc_server");
  EXPECT_EQ(planner.log, "/runs/a/logs/mpc_server.log");
  EXPECT_EQ(planner.argv,
            (Argv{"/bin/mpc_server", "--lcm-url", "udpm://239.255.76.67:7701?ttl=0", "--scene",
                  "walk", "--planner", "ilqg", "--mode", "lockstep", "--iterations", "1",
                  "--threads", "0", "--task", "walk", "--cost", "shaped"}));
  const ChildCommand& sim = e.services[1];
  EXPECT_EQ(sim.name, "sim_server");
  EXPECT_EQ(sim.log, "/runs/a/logs/sim_server.log");
  EXPECT_EQ(sim.argv,
            (Argv{"/bin/sim_server", "--lcm-url", "udpm://239.255.76.67:7701?ttl=0", "--scene",
                  "walk", "--clock", "lockstep", "--plan-every", "10", "--publish-every", "10",
                  "--summary-json", "/runs/a/sim_summary.json", "--wait-for-episode-status"}));
  EXPECT_EQ(e.task_manager.name, "task_manager");
  EXPECT_EQ(e.task_manager.log, "/runs/a/logs/task_manager.log");
  EXPECT_EQ(e.task_manager.argv, (Argv{"/bin/task_manager",
                                       "--lcm-url",
                                       "udpm://239.255.76.67:7701?ttl=0",
                                       "--task",
                                       "walk",
                                       "--scene",
                                       "walk",
                                       "--protocol",
                                       "humanoidbench",
                                       "--episode-seconds",
                                       "0",
                                       "--physics-steps-per-reward",
                                       "10",
                                       "--reward-variant",
                                       "humanoidbench",
                                       "--seed",
                                       "0",
                                       "--reset-noise",
                                       "0.01",
                                       "--cost",
                                       "shaped",
                                       "--walk-speed",
                                       "1",
                                       "--clock",
                                       "lockstep",
                                       "--wait-for",
                                       "sim_server,mpc_server",
                                       "--summary-json",
                                       "/runs/a/summary.json",
                                       "--checkpoint",
                                       "/runs/a/checkpoint.json",
                                       "--git-commit",
                                       "abc123"}));
}

TEST(EpisodeCommands, RealtimeSamplingWithEveryOptionalFlag) {
  scenario::Scenario s = Walk();
  s.planner = "sampling";
  s.clock = "realtime";
  s.realtime_rate = 0.25;
  s.iterations = 2;
  s.threads = 3;
  s.latency_compensation = "off";
  s.split_iteration = "on";
  s.fresh_state = "on";
  s.planner_settings = {{"num_candidates", 8}, {"horizon", 0.35}};
  s.cost = "hb";
  s.cost_parameters = {{"weight.posture", 0.5}};
  s.protocol = "extended";
  s.episode_seconds = 12;
  s.walk_schedule = {{0, 1.0, 0}, {8, 0.6, 30}};
  s.seed = 7;
  const RunFiles f("/runs/a");
  const EpisodeCommands e = MakeEpisodeCommands(s, Options(), f, ResolveCadence(s, kTimestep));
  // Settings in name order (a map), each number with all its digits.
  EXPECT_EQ(e.services[0].argv, (Argv{"/bin/mpc_server",
                                      "--lcm-url",
                                      "udpm://239.255.76.67:7701?ttl=0",
                                      "--scene",
                                      "walk",
                                      "--planner",
                                      "sampling",
                                      "--mode",
                                      "realtime",
                                      "--iterations",
                                      "2",
                                      "--threads",
                                      "3",
                                      "--task",
                                      "walk",
                                      "--cost",
                                      "hb",
                                      "--no-latency-compensation",
                                      "--split-iteration",
                                      "--fresh-state",
                                      "--setting",
                                      "horizon=0.34999999999999998",
                                      "--setting",
                                      "num_candidates=8"}));
  EXPECT_EQ(e.services[1].argv,
            (Argv{"/bin/sim_server", "--lcm-url", "udpm://239.255.76.67:7701?ttl=0", "--scene",
                  "walk", "--clock", "realtime", "--plan-every", "10", "--publish-every", "1",
                  "--summary-json", "/runs/a/sim_summary.json", "--realtime-rate", "0.25"}));
  EXPECT_EQ(e.task_manager.argv, (Argv{"/bin/task_manager",
                                       "--lcm-url",
                                       "udpm://239.255.76.67:7701?ttl=0",
                                       "--task",
                                       "walk",
                                       "--scene",
                                       "walk",
                                       "--protocol",
                                       "extended",
                                       "--episode-seconds",
                                       "12",
                                       "--physics-steps-per-reward",
                                       "10",
                                       "--reward-variant",
                                       "humanoidbench",
                                       "--seed",
                                       "7",
                                       "--reset-noise",
                                       "0.01",
                                       "--cost",
                                       "hb",
                                       "--walk-speed",
                                       "1",
                                       "--clock",
                                       "realtime",
                                       "--wait-for",
                                       "sim_server,mpc_server",
                                       "--summary-json",
                                       "/runs/a/summary.json",
                                       "--checkpoint",
                                       "/runs/a/checkpoint.json",
                                       "--git-commit",
                                       "abc123",
                                       "--cost-param",
                                       "weight.posture=0.5",
                                       "--walk-schedule",
                                       "0:1:0,8:0.6:30"}));
}

TEST(EpisodeCommands, LockstepPlanDelayReachesThePlannerAndTheSim) {
  scenario::Scenario s = Walk();
  s.plan_delay_steps = 4;
  const EpisodeCommands e =
      MakeEpisodeCommands(s, Options(), RunFiles("/runs/a"), ResolveCadence(s, kTimestep));
  const Argv& planner = e.services[0].argv;
  const Argv& sim = e.services[1].argv;
  EXPECT_EQ(Argv(planner.end() - 2, planner.end()), (Argv{"--plan-delay-steps", "4"}));
  EXPECT_EQ(Argv(sim.end() - 3, sim.end()),
            (Argv{"--wait-for-episode-status", "--plan-delay-steps", "4"}));
}

TEST(EpisodeCommands, TheScriptedPlannerIsItsOwnProcessAndTheTaskManagerWaitsForIt) {
  scenario::Scenario s = Walk();
  s.planner = "scripted";
  s.planner_settings = {{"horizon", 0.5}};  // not the scripted planner's: not passed on
  const EpisodeCommands e =
      MakeEpisodeCommands(s, Options(), RunFiles("/runs/a"), ResolveCadence(s, kTimestep));
  EXPECT_EQ(e.services[0].name, "scripted_planner");
  EXPECT_EQ(e.services[0].log, "/runs/a/logs/scripted_planner.log");
  EXPECT_EQ(e.services[0].argv, (Argv{"/bin/scripted_planner", "--lcm-url",
                                      "udpm://239.255.76.67:7701?ttl=0", "--scene", "walk"}));
  const Argv& tm = e.task_manager.argv;
  const auto wait_for = std::find(tm.begin(), tm.end(), "--wait-for");
  ASSERT_NE(wait_for, tm.end());
  EXPECT_EQ(*(wait_for + 1), "sim_server,scripted_planner");
}

TEST(EpisodeCommands, OnTheEstimatorThePlannerReadsTheEstimateAndTheTaskManagerTheTruth) {
  scenario::Scenario s = Walk();
  s.state_source = "estimator";
  const EpisodeCommands e =
      MakeEpisodeCommands(s, Options(), RunFiles("/runs/a"), ResolveCadence(s, kTimestep));
  ASSERT_EQ(e.services.size(), 3u);
  EXPECT_EQ(e.services[0].name, "mpc_server");
  EXPECT_EQ(
      e.services[0].argv,
      (Argv{"/bin/mpc_server", "--lcm-url", "udpm://239.255.76.67:7701?ttl=0", "--scene", "walk",
            "--planner", "ilqg", "--mode", "lockstep", "--iterations", "1", "--threads", "0",
            "--task", "walk", "--cost", "shaped", "--state-channel", "HBMPC_STATE_ESTIMATE"}));
  EXPECT_EQ(e.services[1].name, "state_estimator");
  EXPECT_EQ(e.services[1].log, "/runs/a/logs/state_estimator.log");
  EXPECT_EQ(e.services[1].argv,
            (Argv{"/bin/state_estimator", "--lcm-url", "udpm://239.255.76.67:7701?ttl=0", "--scene",
                  "walk", "--sensors-channel", "HBMPC_SENSORS", "--state-channel",
                  "HBMPC_STATE_ESTIMATE"}));
  EXPECT_EQ(e.services[2].name, "sim_server");
  EXPECT_EQ(
      e.services[2].argv,
      (Argv{"/bin/sim_server", "--lcm-url", "udpm://239.255.76.67:7701?ttl=0", "--scene", "walk",
            "--clock", "lockstep", "--plan-every", "10", "--publish-every", "10", "--summary-json",
            "/runs/a/sim_summary.json", "--wait-for-episode-status", "--publish-sensors"}));
  const Argv& tm = e.task_manager.argv;
  const auto wait_for = std::find(tm.begin(), tm.end(), "--wait-for");
  ASSERT_NE(wait_for, tm.end());
  EXPECT_EQ(*(wait_for + 1), "sim_server,state_estimator,mpc_server");
  // The task manager scores the sim's channel, the default: it is told no other.
  EXPECT_EQ(std::find(tm.begin(), tm.end(), "--state-channel"), tm.end());
  // The scripted stand-in plans from the estimate too.
  s.planner = "scripted";
  const EpisodeCommands scripted =
      MakeEpisodeCommands(s, Options(), RunFiles("/runs/a"), ResolveCadence(s, kTimestep));
  EXPECT_EQ(scripted.services[0].argv,
            (Argv{"/bin/scripted_planner", "--lcm-url", "udpm://239.255.76.67:7701?ttl=0",
                  "--scene", "walk", "--state-channel", "HBMPC_STATE_ESTIMATE"}));
}

TEST(MissingExecutable, NamesTheFirstProcessWhoseBinaryIsNotBuilt) {
  scenario::Scenario s = Walk();
  s.state_source = "estimator";
  const std::string bin =
      (std::filesystem::temp_directory_path() / ("hbmpc_missing_exe_" + std::to_string(getpid())))
          .string();
  std::filesystem::create_directories(bin);
  RunOptions o = Options();
  o.bin_dir = bin;
  for (const char* name : {"mpc_server", "sim_server", "task_manager"}) {
    std::ofstream(bin + "/" + name) << "";
  }
  const EpisodeCommands e =
      MakeEpisodeCommands(s, o, RunFiles("/runs/a"), ResolveCadence(s, kTimestep));
  const std::string missing = MissingExecutable(e);
  EXPECT_NE(missing.find("state_estimator, and there is no " + bin + "/state_estimator"),
            std::string::npos)
      << missing;
  EXPECT_NE(missing.find("state_source: estimator"), std::string::npos) << missing;
  EXPECT_NE(missing.find("--target state_estimator"), std::string::npos) << missing;
  s.state_source = "truth";  // the same build runs on the truth
  EXPECT_EQ(MissingExecutable(
                MakeEpisodeCommands(s, o, RunFiles("/runs/a"), ResolveCadence(s, kTimestep))),
            "");
  std::filesystem::remove_all(bin);
}

TEST(RecorderCommand, RecordsIntoTheRunFolderWithTheResolvedScenario) {
  scenario::Scenario s = Walk();
  s.seed = 9;
  const ChildCommand c = RecorderCommand(s, Options(), RunFiles("/runs/a"));
  EXPECT_EQ(c.name, "logger");
  EXPECT_EQ(c.log, "/runs/a/logs/logger.log");
  EXPECT_EQ(c.argv, (Argv{"/bin/logger", "--lcm-url", "udpm://239.255.76.67:7701?ttl=0", "record",
                          "/runs/a/run.lcmlog", "--git-commit", "abc123", "--config-file",
                          "/runs/a/scenario.yaml", "--seed", "9", "--stats-json",
                          "/runs/a/logger_stats.json"}));
}

TEST(CheckConfigCommand, AsksMpcServerForTheCostAndThePlanner) {
  scenario::Scenario s = Walk();
  s.cost_parameters = {{"weight.posture", 0.5}};
  s.planner_settings = {{"horizon", 0.5}};
  EXPECT_EQ(CheckConfigCommand(s, Options()),
            (Argv{"/bin/mpc_server", "--scene", "walk", "--task", "walk", "--cost", "shaped",
                  "--check-config", "all", "--cost-param", "weight.posture=0.5", "--planner",
                  "ilqg", "--setting", "horizon=0.5"}));
  s.planner = "scripted";  // plans without mpc_server's planners: only the cost is checked
  EXPECT_EQ(CheckConfigCommand(s, Options()),
            (Argv{"/bin/mpc_server", "--scene", "walk", "--task", "walk", "--cost", "shaped",
                  "--check-config", "cost", "--cost-param", "weight.posture=0.5"}));
}

TEST(CheckConfigError, NamesTheScenarioKeyOfWhatMpcServerRefused) {
  const scenario::Scenario s = Walk();
  EXPECT_EQ(CheckConfigError(s, 0, ""), "");
  // mpc_server's own log lines come before its answer (they share the pipe).
  EXPECT_EQ(CheckConfigError(s, 2,
                             "[info] loading\nrefused --cost-param weight.speed: cost has no "
                             "parameter 'weight.speed'\n"),
            "walk.yaml: key 'cost_parameters.weight.speed': cost has no parameter 'weight.speed'");
  // A reason of several lines is kept whole.
  EXPECT_EQ(CheckConfigError(s, 2,
                             "refused --cost: the model lacks sensors it reads:\n  missing sensor "
                             "'head_pos'\n  missing sensor 'torso_pos'\n"),
            "walk.yaml: key 'cost': 'shaped' does not fit task walk on scene 'walk': the model "
            "lacks sensors it reads:\n  missing sensor 'head_pos'\n  missing sensor 'torso_pos'");
  EXPECT_EQ(CheckConfigError(s, 2, "refused --setting: planner ilqg has no setting 'x'\n"),
            "walk.yaml: key 'planner_settings' (planner ilqg): planner ilqg has no setting 'x'");
}

TEST(CheckConfigError, AFailedCheckSaysSoWithItsOutput) {
  const scenario::Scenario s = Walk();
  const std::string error = CheckConfigError(s, 134, "Segmentation fault\n");
  EXPECT_NE(error.find("walk.yaml: the settings could not be checked"), std::string::npos) << error;
  EXPECT_NE(error.find("status 134"), std::string::npos) << error;
  EXPECT_NE(error.find("Segmentation fault"), std::string::npos) << error;
  // Exit 2 without an answer line (the scene did not load there): not read as a refusal.
  EXPECT_NE(CheckConfigError(s, 2, "mpc_server: cannot load\n").find("could not be checked"),
            std::string::npos);
}

}  // namespace
}  // namespace hbmpc::launcher
