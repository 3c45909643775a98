#pragma once
// Scenario files: what one `hbmpc run` runs. YAML, every key optional except `task`; unknown keys,
// wrong types and out-of-range values are errors naming the file, the key and what is allowed.
//
//   base: walk.yaml            # start from another scenario file (relative path); keys here win
//   task: walk                 # stand | walk | push
//   scene: walk                # a scene name or MJCF path (default: the task's scene)
//   protocol: humanoidbench    # humanoidbench | paper | extended
//   episode_seconds: 0         # 0: the protocol's length
//   physics_steps_per_reward: 0  # 0: the protocol's cadence
//   reward_variant: humanoidbench  # humanoidbench | mjpc_port
//   planner: ilqg              # ilqg | sampling | scripted (a stand-in for tests)
//   planner_settings: {horizon: 0.35, planning_timestep: 0.015}   # name: number
//   cost: shaped               # shaped | hb
//   cost_parameters: {weight.posture: 0.025}                       # name: number
//   clock: lockstep            # lockstep | realtime
//   realtime_rate: 1.0         # realtime: sim seconds per wall second (e.g. 0.25 on a slow
//   machine) plan_every: 10             # physics steps between plans (lockstep) publish_every: 0
//   # physics steps between states; divides the reward cadence
//                              # (0: the reward cadence in lockstep, every step in realtime, so
//                              # that a realtime planner always starts from a fresh state)
//   iterations: 1              # planner iterations per plan (lockstep)
//   plan_delay_steps: 0        # lockstep: the sim holds each plan back this many physics steps
//                              # and the planner compensates by as many — realtime latency,
//                              # reproducible seed by seed
//   latency_compensation: on   # realtime: plan from the state rolled forward by the delay | off
//   split_iteration: off       # realtime: on = take the newest state between an iteration's halves
//   fresh_state: off           # realtime: on = start each iteration on a state newer than the
//                              # last plan (waiting for it) instead of the newest one waiting
//   state_source: truth        # what the planner plans from: truth (the sim's state) |
//                              # estimator (state_estimator's estimate from the sim's sensor
//                              # messages; `hbmpc run` starts it); the score is the truth's
//   threads: 0                 # planner threads (0: all hardware threads)
//   seed: 0
//   reset_noise: 0.01
//   walk_speed: 1.0
//   walk_schedule:             # extended Walk: goals from each time on (s, m/s, degrees)
//     - {at: 0, speed: 1.0, direction: 0}
//     - {at: 8, speed: 0.6, direction: 30}
//                              # or, e.g. with --set, the text form "0:1:0,8:0.6:30"
//   timeout_seconds: 0         # wall-clock limit of the run (0: none)
//   plant: {friction: 0.5, payload: {body: torso_link, mass: 5, pos: [0, 0, 0]}}
//                              # the sim's plant, never the planner's model (plant/README.md:
//                              # friction, payload, mass_scale, servo_gain_scale,
//                              # joint_damping_scale, armature_scale, push_box_mass,
//                              # push_box_friction); absent or null: the shipped scene
//   plant_randomization: {friction: [0.5, 1.0], payload: {body: torso_link, mass: [0, 5]}}
//                              # [lo, hi] per key, drawn uniformly on [lo, hi) once per episode
//                              # from the seed, on top of plant
//   planner_model: {friction: 0.5}
//                              # the planner's model, never the sim's: the same keys as plant,
//                              # applied to mpc_server's copy of the scene (plan on a
//                              # conservative model); absent or null: the shipped scene
//   realtime_resources:        # what the realtime processes ask of the OS (realtime_resources/):
//     priority: fifo:50        # none | nice:N | fifo:N, for sim, planner and task_manager alike,
//                              # or per process: {sim: fifo:60, planner: fifo:50}
//     cpus: {sim: "0", planner: "1"}  # CPU lists ("0,1", "0-3"), one for all or per process
//     lock_memory: true        # mlockall, all or per process ({planner: true})
//                              # absent: none asked (the default). Each process's start-up report
//                              # of what it got goes into summary.json (realtime_resources).
//   plan_budget_ms: 0          # realtime: a plan's time budget; slower iterations make the
//                              # planner do less (mpc_server/degradation.h); 0: off
//   pushes: [{at: 6, body: pelvis, force: [0, 150, 0], duration: 0.1}]
//   random_pushes: {every: [4, 8], impulse: 20, duration: 0.1, body: pelvis, start: 0}
//   velocity_kicks: {every: [15, 15], max_dv_xy: 1, max_dv_z: 0, body: pelvis, start: 0}
//                              # disturbances the sim applies (disturbances/README.md), seeded
//                              # by the episode's seed; absent, [] or null: none
//   sensor_noise: default      # the sim also publishes what the robot's sensors measure
//                              # (robot_sensors_t, every physics step), with this noise
//                              # (sensors/README.md): off (exact readings) | default | a map of
//                              # keys overriding the defaults ({drop_probability: 0.01});
//                              # absent or null: no sensor messages
//
// `--set key=value` overrides any key; map entries as `planner_settings.horizon=0.5`, plant keys
// as `plant.friction=0.5` or `plant_randomization.payload.mass=[0, 5]`. A plant: section (in a
// file, its base or --set) changes the keys it names and keeps the others; a key set to null (~)
// goes back to the shipped scene's value, and `plant: ~` drops them all.
// random_pushes:, velocity_kicks: and sensor_noise: merge the same way
// (`--set random_pushes.impulse=20`); pushes: is a list, replaced whole
// (`--set 'pushes=[{at: 1, force: [0, 150, 0]}]'`).

#include <mujoco/mujoco.h>

#include <array>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "disturbances/schedule.h"
#include "plant/plant.h"
#include "realtime_resources/realtime_resources.h"
#include "sensors/noise.h"
#include "task_manager/walk_schedule.h"

namespace hbmpc::scenario {

// The realtime processes' requests (realtime_resources.h), each process its own.
struct RealtimeResources {
  realtime_resources::Request sim, planner, task_manager;
  bool IsDefault() const {
    return sim.IsDefault() && planner.IsDefault() && task_manager.IsDefault();
  }
  // Each process's request under its scenario name (sim, planner, task_manager), in that order.
  std::array<std::pair<const char*, realtime_resources::Request*>, 3> ByProcess() {
    return {{{"sim", &sim}, {"planner", &planner}, {"task_manager", &task_manager}}};
  }
  std::array<std::pair<const char*, const realtime_resources::Request*>, 3> ByProcess() const {
    return {{{"sim", &sim}, {"planner", &planner}, {"task_manager", &task_manager}}};
  }
};

struct Scenario {
  std::string source = "<defaults>";  // the file it came from, for messages
  std::string task;
  std::string scene;
  std::string protocol = "humanoidbench";
  double episode_seconds = 0;
  int physics_steps_per_reward = 0;
  std::string reward_variant = "humanoidbench";
  std::string planner = "ilqg";
  std::map<std::string, double> planner_settings;
  std::string cost = "shaped";
  std::map<std::string, double> cost_parameters;
  std::string clock = "lockstep";
  double realtime_rate = 1.0;
  int plan_every = 10;
  int publish_every = 0;
  int iterations = 1;
  int plan_delay_steps = 0;
  std::string latency_compensation = "on";
  std::string split_iteration = "off";
  std::string fresh_state = "off";
  // What the planner plans from: "truth", the sim's state (HBMPC_STATE); "estimator", the
  // state_estimator's estimate (HBMPC_STATE_ESTIMATE) from the sim's sensor messages. The score is
  // the truth's either way.
  std::string state_source = "truth";
  int threads = 0;
  int64_t seed = 0;
  double reset_noise = 0.01;
  double walk_speed = 1.0;
  // Empty: walk_speed along world x throughout. Needs task walk and protocol extended; the
  // schedule then owns the planner's goal.speed and goal.direction (use goal.speed_offset).
  std::vector<task_manager::WalkGoal> walk_schedule;
  double timeout_seconds = 0;
  // The sim's plant and its per-episode ranges (plant/README.md); sim_server alone applies them.
  plant::PlantSpec plant;
  plant::PlantRandomization plant_randomization;
  // The planner's model (the same keys): mpc_server alone applies it, the sim never.
  plant::PlantSpec planner_model;
  RealtimeResources realtime_resources;
  double plan_budget_ms = 0;
  // pushes:, random_pushes:, velocity_kicks: (disturbances/README.md); sim_server applies them.
  disturbances::DisturbanceSpec disturbances;
  // sensor_noise: (sensors/README.md); sim_server publishes sensor messages with it. Absent: none.
  std::optional<sensors::NoiseSpec> sensor_noise;
};

// Thrown for anything wrong in a scenario; what() names the file, the key and what is allowed.
struct ScenarioError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// Reads a scenario file and applies the `key=value` overrides in order.
Scenario LoadScenario(const std::string& path, const std::vector<std::string>& overrides = {});

// The scenario as YAML with every key resolved (written beside each run's results).
std::string ToYaml(const Scenario& scenario);

// Throws ScenarioError naming the file and the key (e.g. "key 'plant.payload.body'") when the
// plant or its ranges do not fit the scene's model: a payload on a body the robot does not have, a
// servo group without servos, a push_box key on a scene without the box.
void CheckPlantFitsScene(const Scenario& scenario, const mjModel* scene);

// Throws ScenarioError naming the key ("key 'realtime_resources.cpus.sim'") when a process's CPU
// list names a CPU this process may not use (sched_getaffinity): a check of the machine that runs
// the scenario, not of the file, so that a log recorded elsewhere still loads.
void CheckCpusFitThisMachine(const Scenario& scenario);
// Throws ScenarioError naming the file and the key (e.g. "key 'pushes[0].body'") when a
// disturbance names a body the scene does not have, or kicks a body without a free joint.
void CheckDisturbancesFitScene(const Scenario& scenario, const mjModel* scene);

// The plant sim_server applies in the run's episode: plant_randomization drawn from the seed the
// task manager resets with (the scenario's) on top of plant — plant::Draw, so the same values.
plant::PlantSpec DrawnPlant(const Scenario& scenario);

}  // namespace hbmpc::scenario
