// Scenario 8 of issue 8: a bad configuration through `hbmpc run` is exit code 2, with a message
// that names the file, the key or element, and what is allowed, and nothing is started or created.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "tests/reliability/run_dir.h"
#include "tests/support/process.h"

namespace hbmpc {
namespace {

using reliability::FreshDir;
using reliability::NothingLeftBehind;
using reliability::Slurp;

struct BadConfig {
  std::string name;
  std::string yaml;  // written to DIR/<name>.yaml; empty: the file is not written
  std::vector<std::string> extra_args;
  std::vector<std::string> message_parts;  // each must appear in the output; "@" is DIR
};

// Compiles as XML but not as MJCF: a geom type MuJoCo does not know.
constexpr char kUncompilableScene[] =
    "<mujoco><worldbody><body><geom type=\"teapot\" size=\"1\"/></body></worldbody></mujoco>\n";

// A scene that compiles but is not the H1: no task cost fits it.
constexpr char kPendulumScene[] =
    "<mujoco><worldbody><body><joint name=\"hinge\" type=\"hinge\"/><geom type=\"capsule\" "
    "size=\"0.05\" fromto=\"0 0 0 0 0 -1\"/></body></worldbody><actuator><motor "
    "joint=\"hinge\"/></actuator></mujoco>\n";

// The H1 with a Push target marker but no box: it passes the marker check, and the Push cost then
// finds no box to read. MuJoCo 2.2.2 resolves an include against the scene's folder, so the H1 is
// named relative to it.
std::string PushSceneWithoutTheBox(const std::string& dir) {
  const std::string h1 =
      std::filesystem::relative(std::string(HBMPC_ASSETS_DIR) + "/h1/h1.xml", dir).string();
  return "<mujoco>\n  <include file=\"" + h1 +
         "\"/>\n"
         "  <worldbody>\n"
         "    <geom name=\"floor\" type=\"plane\" size=\"0 0 0.05\"/>\n"
         "    <body name=\"target\" mocap=\"true\" pos=\"0.85 0 1\">\n"
         "      <geom type=\"sphere\" size=\"0.05\" contype=\"0\" conaffinity=\"0\"/>\n"
         "    </body>\n"
         "  </worldbody>\n"
         "  <keyframe>\n"
         "    <key name=\"home\" mpos=\"0.85 0 1\" qpos=\"0 0 0.98 1 0 0 0  0 0 -0.4 0.8 -0.4  0 0 "
         "-0.4 0.8 -0.4  0  0 0 0 0  0 0 0 0\"/>\n"
         "  </keyframe>\n"
         "</mujoco>\n";
}

std::vector<BadConfig> Table() {
  return {
      {"missing_file", "", {}, {"@/missing_file.yaml: no such scenario file"}},
      {"not_yaml", "task: [stand\n", {}, {"@/not_yaml.yaml: not valid YAML"}},
      {"no_task",
       "seed: 1\n",
       {},
       {"@/no_task.yaml: key 'task' is required", "stand | walk | push"}},
      {"unknown_key",
       "task: stand\nepisode_secs: 1\n",
       {},
       {"@/unknown_key.yaml: key 'episode_secs': unknown key", "episode_seconds"}},
      {"wrong_type",
       "task: stand\nseed: zero\n",
       {},
       {"@/wrong_type.yaml: key 'seed': 'zero' is not an integer"}},
      {"wrong_type_map",
       "task: stand\nplanner_settings: 0.35\n",
       {},
       {"@/wrong_type_map.yaml: key 'planner_settings': expected a map of name: number"}},
      {"wrong_type_setting",
       "task: stand\nplanner_settings: {horizon: long}\n",
       {},
       {"key 'planner_settings.horizon': 'long' is not a finite number"}},
      {"out_of_range",
       "task: stand\nreset_noise: 2\n",
       {},
       {"@/out_of_range.yaml: key 'reset_noise': 2 is outside [0, 1]"}},
      {"unknown_choice",
       "task: stand\nplanner: mppi\n",
       {},
       {"key 'planner': 'mppi' is not one of ilqg | sampling | scripted"}},
      {"unknown_cost_variant",
       "task: walk\ncost: fancy\n",
       {},
       {"key 'cost': 'fancy' is not one of shaped | hb"}},
      {"unknown_state_source",
       "task: walk\nstate_source: kalman\n",
       {},
       {"key 'state_source': 'kalman' is not one of truth | estimator"}},
      {"bad_override",
       "task: stand\n",
       {"--set", "iterations=0"},
       {"--set iterations=0: key 'iterations'", "[1, 10000]"}},
      {"missing_scene",
       "task: stand\nscene: @/nowhere.xml\n",
       {},
       {"@/missing_scene.yaml: key 'scene'", "@/nowhere.xml", "does not exist"}},
      {"scene_does_not_compile",
       "task: stand\nscene: @/teapot.xml\n",
       {},
       {"@/scene_does_not_compile.yaml: key 'scene'", "@/teapot.xml", "Element 'geom'"}},
      {"stand_on_the_push_scene",
       "task: stand\nscene: push\n",
       {},
       {"@/stand_on_the_push_scene.yaml: key 'scene': 'push' has a target marker", "scene: stand"}},
      {"push_on_the_walk_scene",
       "task: push\nscene: walk\nplanner: sampling\n",
       {},
       {"key 'scene': 'walk' has no target marker (mocap body), which task push needs",
        "scene: push"}},
      {"unknown_cost_parameter",
       "task: stand\ncost_parameters: {weight.speed: 1}\n",
       {},
       {"@/unknown_cost_parameter.yaml: key 'cost_parameters.weight.speed'",
        "allowed: goal.head_height"}},
      // Cadences the run cannot keep (launcher/run_commands.h, ResolveCadence): refused before
      // the output folder is made, like every other mistake.
      {"publish_every_not_dividing",
       "task: stand\npublish_every: 3\n",
       {},
       {"@/publish_every_not_dividing.yaml: key 'publish_every': 3 does not divide the reward "
        "cadence of 10 physics steps"}},
      {"plan_delay_in_realtime",
       "task: stand\nclock: realtime\nplan_delay_steps: 2\n",
       {},
       {"@/plan_delay_in_realtime.yaml: key 'plan_delay_steps'", "clock realtime"}},
      // A cost and a planner that do not fit the task (launcher/run.cc, CheckFitsTheTask: asked of
      // mpc_server --check-config).
      {"cost_on_a_scene_without_the_h1",
       "task: stand\nscene: @/pendulum.xml\n",
       {},
       {"@/cost_on_a_scene_without_the_h1.yaml: key 'cost': 'shaped' does not fit task stand on "
        "scene '@/pendulum.xml'",
        "lacks sensors it reads (see assets/README.md)", "missing sensor 'head_pos'"}},
      {"push_cost_without_its_box",
       "task: push\nplanner: sampling\nscene: @/push_without_box.xml\n",
       {},
       {"@/push_cost_without_its_box.yaml: key 'cost': 'shaped' does not fit task push on scene "
        "'@/push_without_box.xml'",
        "missing sensor 'box_pos'"}},
      {"setting_of_another_planner",
       "task: push\nplanner: sampling\nplanner_settings: {derivative_skip: 1}\n",
       {},
       {"@/setting_of_another_planner.yaml: key 'planner_settings' (planner sampling)",
        "no setting 'derivative_skip'",
        "allowed: absolute_noise, end_link_contacts, horizon, interpolation, noise_std, "
        "num_candidates"}},
      // The sim's plant (scenario/scenario.h, plant/README.md): values in LoadScenario, what
      // needs the scene (the payload's body) in RunScenario, both before anything starts.
      {"plant_negative_friction",
       "task: stand\nplant: {friction: -0.1}\n",
       {},
       {"@/plant_negative_friction.yaml: key 'plant.friction': got -0.1; allowed: [1e-05, inf)"}},
      {"plant_unknown_payload_body",
       "task: stand\nplant: {payload: {body: tail, mass: 5}}\n",
       {},
       {"@/plant_unknown_payload_body.yaml: key 'plant.payload.body': 'tail' is not a body of the "
        "robot; allowed: pelvis, "}},
      {"plant_mass_scale_zero",
       "task: stand\nplant: {mass_scale: 0}\n",
       {},
       {"@/plant_mass_scale_zero.yaml: key 'plant.mass_scale': got 0; allowed: (0, inf)"}},
      {"plant_range_reversed",
       "task: stand\nplant_randomization: {friction: [0.9, 0.5]}\n",
       {},
       {"@/plant_range_reversed.yaml: key 'plant_randomization.friction': got [0.9, 0.5]; lo must "
        "be <= hi"}},
      {"plant_override_negative_mass",
       "task: stand\n",
       {"--set", "plant.payload={body: torso_link, mass: -5}"},
       {"--set plant.payload={body: torso_link, mass: -5}: key 'plant.payload.mass': got -5; "
        "allowed: [0, inf)"}},
      // What the realtime processes ask of the OS (realtime_resources/), and the planner's budget.
      {"realtime_priority_out_of_range",
       "task: stand\nclock: realtime\nrealtime_resources: {priority: fifo:100}\n",
       {},
       {"@/realtime_priority_out_of_range.yaml: key 'realtime_resources.priority': 'fifo:100' is "
        "not a priority (allowed: none | nice:N with N in [-20, 19] | fifo:N with N in [1, 99])"}},
      {"realtime_cpus_malformed",
       "task: stand\nrealtime_resources: {cpus: {sim: 1-0}}\n",
       {},
       {"@/realtime_cpus_malformed.yaml: key 'realtime_resources.cpus.sim': '1-0' is not a CPU "
        "list (range '1-0' runs backwards"}},
      {"realtime_cpu_not_allowed",
       "task: stand\nrealtime_resources: {cpus: \"999\"}\n",
       {},
       {"@/realtime_cpu_not_allowed.yaml: key 'realtime_resources.cpus.sim': CPU 999 is not in "
        "this process's allowed set"}},
      {"realtime_unknown_process",
       "task: stand\nrealtime_resources: {lock_memory: {viewer: true}}\n",
       {},
       {"@/realtime_unknown_process.yaml: key 'realtime_resources.lock_memory.viewer': unknown "
        "process (allowed: sim, planner, task_manager)"}},
      {"realtime_lock_memory_not_a_bool",
       "task: stand\n",
       {"--set", "realtime_resources.lock_memory.planner=maybe"},
       {"--set realtime_resources.lock_memory.planner=maybe: key "
        "'realtime_resources.lock_memory.planner': 'maybe' is not true or false"}},
      {"plan_budget_in_lockstep",
       "task: stand\nplan_budget_ms: 20\n",
       {},
       {"@/plan_budget_in_lockstep.yaml: key 'plan_budget_ms'", "clock lockstep"}},
      // Disturbances (disturbances/README.md): values in LoadScenario, the bodies in RunScenario.
      {"push_zero_duration",
       "task: stand\npushes: [{at: 1, force: [0, 100, 0], duration: 0}]\n",
       {},
       {"@/push_zero_duration.yaml: key 'pushes[0].duration': got 0; allowed: (0, inf) s"}},
      {"push_unknown_body",
       "task: stand\npushes: [{at: 1, body: tail, force: [0, 100, 0]}]\n",
       {},
       {"@/push_unknown_body.yaml: key 'pushes[0].body': 'tail' is not a body of the model; "
        "allowed: "}},
      {"random_pushes_interval_reversed",
       "task: stand\nrandom_pushes: {every: [8, 4], impulse: 20}\n",
       {},
       {"@/random_pushes_interval_reversed.yaml: key 'random_pushes.every': got [8, 4]"}},
      {"random_pushes_override_negative_impulse",
       "task: stand\nrandom_pushes: {every: [4, 8], impulse: 20}\n",
       {"--set", "random_pushes.impulse=-20"},
       {"--set random_pushes.impulse=-20: key 'random_pushes.impulse': got -20; allowed: (0, "
        "inf)"}},
      {"kick_without_free_joint",
       "task: stand\nvelocity_kicks: {every: [15, 15], max_dv_xy: 1, body: torso_link}\n",
       {},
       {"@/kick_without_free_joint.yaml: key 'velocity_kicks.body': body 'torso_link' has no free "
        "joint"}},
      {"pushes_not_a_list",
       "task: stand\npushes: {at: 1, force: [0, 100, 0]}\n",
       {},
       {"@/pushes_not_a_list.yaml: key 'pushes': expected a list of {at, body, force, duration}"}},
      // Sensor noise (sensors/README.md).
      {"sensor_noise_drop_out_of_range",
       "task: stand\nsensor_noise: {drop_probability: 1.5}\n",
       {},
       {"@/sensor_noise_drop_out_of_range.yaml: key 'sensor_noise.drop_probability': 1.5 is "
        "outside [0, 0.99] per message"}},
      {"sensor_noise_unknown_key",
       "task: stand\nsensor_noise: {gyro_nosie: 1}\n",
       {},
       {"@/sensor_noise_unknown_key.yaml: key 'sensor_noise.gyro_nosie': unknown key; allowed: "
        "gyro_noise_density, "}},
      {"sensor_noise_unknown_preset",
       "task: stand\nsensor_noise: loud\n",
       {},
       {"@/sensor_noise_unknown_preset.yaml: key 'sensor_noise': expected off, default or a map"}},
      {"sensor_noise_override_negative",
       "task: stand\nsensor_noise: default\n",
       {"--set", "sensor_noise.gyro_noise_density=-1"},
       {"--set sensor_noise.gyro_noise_density=-1: key 'sensor_noise.gyro_noise_density': -1 is "
        "outside [0, 0.1] rad/s/sqrt(Hz)"}},
  };
}

std::string WithDir(std::string text, const std::string& dir) {
  for (size_t at = text.find('@'); at != std::string::npos; at = text.find('@', at + dir.size())) {
    text.replace(at, 1, dir);
  }
  return text;
}

TEST(BadConfig, EveryBadScenarioIsExitTwoWithAMessageNamingWhatIsWrongAndStartsNothing) {
  const std::string root = FreshDir("bad_config");
  std::ofstream(root + "/teapot.xml") << kUncompilableScene;
  std::ofstream(root + "/pendulum.xml") << kPendulumScene;
  std::ofstream(root + "/push_without_box.xml") << PushSceneWithoutTheBox(root);
  for (const BadConfig& c : Table()) {
    SCOPED_TRACE(c.name);
    const std::string scenario = root + "/" + c.name + ".yaml";
    if (!c.yaml.empty()) std::ofstream(scenario) << WithDir(c.yaml, root);
    const std::string out = root + "/out_" + c.name;
    std::vector<std::string> argv = {
        testing::BinPath("hbmpc"), "run", scenario, "--out", out, "--quiet"};
    argv.insert(argv.end(), c.extra_args.begin(), c.extra_args.end());
    const std::string log = root + "/" + c.name + ".log";
    testing::Process hbmpc(argv, log);
    EXPECT_EQ(hbmpc.Wait(60).value_or(-1), 2) << Slurp(log);
    const std::string message = Slurp(log);
    for (const std::string& part : c.message_parts) {
      EXPECT_NE(message.find(WithDir(part, root)), std::string::npos)
          << "missing '" << WithDir(part, root) << "' in:\n"
          << message;
    }
    EXPECT_FALSE(std::filesystem::exists(out)) << "a rejected scenario created its output folder";
    EXPECT_TRUE(NothingLeftBehind(out));
  }
}

// A process started by hand with a bad flag: exit code 2, and the message in its output.
struct FlagCase {
  std::string binary;
  std::vector<std::string> args;
  std::string message;
};

void ExpectExitTwoNaming(const std::string& root, const std::vector<FlagCase>& cases) {
  for (size_t i = 0; i < cases.size(); ++i) {
    const FlagCase& c = cases[i];
    SCOPED_TRACE(c.binary + " " + c.args.back());
    std::vector<std::string> argv = {testing::BinPath(c.binary)};
    argv.insert(argv.end(), c.args.begin(), c.args.end());
    const std::string log = root + "/case" + std::to_string(i) + ".log";
    testing::Process process(argv, log);
    EXPECT_EQ(process.Wait(30).value_or(-1), 2) << Slurp(log);
    const std::string message = Slurp(log);
    EXPECT_NE(message.find(c.message), std::string::npos) << "missing '" << c.message << "' in:\n"
                                                          << message;
  }
}

// The processes' own NAME=NUMBER flags: a value with anything after the number (task_manager used
// to read "1.5x" as 1.5) is exit code 2 with a message naming the flag and what to write, before
// any bus is opened.
TEST(BadConfig, ANumberFlagWithTrailingCharactersIsExitTwoNamingTheFlag) {
  ExpectExitTwoNaming(
      FreshDir("bad_number_flags"),
      {{"task_manager",
        {"--task", "walk", "--cost-param", "goal.speed=1.5x"},
        "--cost-param goal.speed=1.5x: '1.5x' is not a finite number (write e.g. 0.5"},
       {"task_manager",
        {"--task", "walk", "--cost-param", "goal.speed"},
        "--cost-param goal.speed: expected NAME=NUMBER"},
       {"mpc_server",
        {"--task", "stand", "--setting", "horizon=nan"},
        "--setting horizon=nan: 'nan' is not a finite number"}});
}

// sim_server's --plant and --plant-randomization given by hand: checked, against the scene, before
// the bus opens; a bad one is exit code 2 naming the key and the allowed range.
TEST(BadConfig, ABadPlantFlagIsExitTwoNamingTheKey) {
  ExpectExitTwoNaming(
      FreshDir("bad_plant_flags"),
      {{"sim_server",
        {"--plant", "{\"friction\": -1}"},
        "plant.friction: got -1; allowed: [1e-05, inf)"},
       {"sim_server", {"--plant", "{\"friction\": 0.5"}, "--plant: not valid JSON"},
       {"sim_server",
        {"--plant", "{\"mass_scale\": 0}"},
        "plant.mass_scale: got 0; allowed: (0, inf)"},
       {"sim_server",
        {"--plant", "{\"payload\": {\"body\": \"tail\", \"mass\": 5}}"},
        "plant.payload.body: 'tail' is not a body of the robot; allowed: pelvis"},
       {"sim_server",
        {"--plant-randomization", "{\"payload\": {\"body\": \"tail\", \"mass\": [0, 1]}}"},
        "plant_randomization.payload.body: 'tail' is not a body of the robot"},
       {"sim_server",
        {"--plant-randomization", "{\"friction\": [0.9, 0.5]}"},
        "plant_randomization.friction: got [0.9, 0.5]; lo must be <= hi"}});
}

// The realtime processes' --priority, --cpus and --plan-budget-ms given by hand: a bad value is
// exit code 2 naming the flag (realtime_resources/); what the OS refuses is only a warning.
TEST(BadConfig, ABadRealtimeResourceFlagIsExitTwoNamingTheFlag) {
  ExpectExitTwoNaming(
      FreshDir("bad_realtime_flags"),
      {{"sim_server", {"--priority", "fifo:0"}, "--priority: 'fifo:0' is not a priority"},
       {"mpc_server", {"--task", "stand", "--cpus", "0-x"}, "--cpus: '0-x' is not a CPU list"},
       {"task_manager",
        {"--task", "stand", "--cpus", "999"},
        "--cpus: CPU 999 is not in this process's allowed set"},
       {"mpc_server",
        {"--task", "stand", "--plan-budget-ms", "20"},
        "--plan-budget-ms degrades realtime plans: it needs --mode realtime"}});
}

// sim_server's --disturbances given by hand: parsed and checked against the scene before the bus
// opens; a bad one is exit code 2 naming the key.
TEST(BadConfig, ABadDisturbancesFlagIsExitTwoNamingTheKey) {
  ExpectExitTwoNaming(
      FreshDir("bad_disturbance_flags"),
      {{"sim_server", {"--disturbances", "{\"pushes\": ["}, "--disturbances: not valid JSON"},
       {"sim_server",
        {"--disturbances", "{\"random_pushes\": {\"every\": [4, 8], \"impulse\": -1}}"},
        "random_pushes.impulse: got -1; allowed: (0, inf)"},
       {"sim_server",
        {"--disturbances", "{\"pushes\": [{\"at\": 1, \"body\": \"tail\", \"force\": [0, 1, 0]}]}"},
        "pushes[0].body: 'tail' is not a body of the model"},
       {"sim_server",
        {"--disturbances", "{\"gusts\": {}}"},
        "disturbances.gusts: unknown key; allowed: pushes, random_pushes, velocity_kicks"}});
}

// sim_server's --sensor-noise given by hand: parsed before the bus opens; a bad one is exit code 2
// naming the key and the allowed range.
TEST(BadConfig, ABadSensorNoiseFlagIsExitTwoNamingTheKey) {
  ExpectExitTwoNaming(
      FreshDir("bad_sensor_noise_flags"),
      {{"sim_server",
        {"--publish-sensors", "--sensor-noise", "{\"drop_probability\": 2}"},
        "sensor_noise.drop_probability: 2 is outside [0, 0.99] per message"},
       {"sim_server",
        {"--publish-sensors", "--sensor-noise", "{\"drop_probability\": "},
        "--sensor-noise: not valid JSON"},
       {"sim_server",
        {"--publish-sensors", "--sensor-noise", "{\"gyro\": 0}"},
        "sensor_noise.gyro: unknown key; allowed: gyro_noise_density"},
       {"sim_server", {"--sensor-noise", "off"}, "--sensor-noise needs --publish-sensors"}});
}

}  // namespace
}  // namespace hbmpc
