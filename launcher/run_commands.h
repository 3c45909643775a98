#pragma once
// The command lines of one `hbmpc run`, from the scenario alone: pure functions, so that what each
// process is told can be read (and tested) without starting it. A new process of the run is one
// more ChildCommand in EpisodeCommands; a new flag is a line in its process's function.

#include <string>
#include <vector>

#include "launcher/run.h"
#include "scenario/scenario.h"

namespace hbmpc::launcher {

// Where one run's files go, all under out_dir.
struct RunFiles {
  explicit RunFiles(const std::string& out_dir);
  std::string out_dir;
  std::string logs;           // DIR/logs: one log per process, named after it
  std::string scenario_yaml;  // the scenario with every key resolved
  std::string summary;        // the task manager's summary.json
  std::string checkpoint;     // the task manager's progress (a restart by hand resumes from it)
  std::string sim_summary;
  std::string recording;  // the logger's run.lcmlog
  std::string recorder_stats;
  std::string estimation_trace;  // state_source: estimator: estimate against truth, for plots
};

// The physics-step cadences the scenario resolves to on its scene.
struct Cadence {
  int physics_steps_per_reward = 0;  // the protocol's (the task manager scores at multiples of it)
  int publish_every = 0;             // physics steps between the sim's states
};

// The protocol's reward cadence on a scene of this physics timestep and the sim's state cadence
// (publish_every 0: the reward cadence in lockstep, every step in realtime). Throws ScenarioError
// for a publish_every that does not divide the reward cadence, and for plan_delay_steps without
// the lockstep clock and an MPC planner.
Cadence ResolveCadence(const scenario::Scenario& s, double physics_timestep);

// One process of the run: its name (as its heartbeats and its log file say), its command line and
// its log.
struct ChildCommand {
  std::string name;
  std::vector<std::string> argv;
  std::string log;
};

// The process that plans: mpc_server, or scripted_planner for `planner: scripted`.
ChildCommand PlannerCommand(const scenario::Scenario& s, const RunOptions& o, const RunFiles& f);
// With a plant: --plant and --plant-randomization (plant::Describe's JSON), the sim's only;
// with disturbances: --disturbances (disturbances::Describe's JSON); with sensor_noise:
// --publish-sensors and --sensor-noise (sensors::Describe's JSON).
ChildCommand SimCommand(const scenario::Scenario& s, const RunOptions& o, const RunFiles& f,
                        const Cadence& c);
// DIR/scenario.yaml: ToYaml, and with a plant a last comment line `# plant_drawn: JSON`, the plant
// sim_server applies in the run's episode (scenario::DrawnPlant), every value — what the logger
// stores in the log's run_metadata_t.config_yaml.
std::string ScenarioFileText(const scenario::Scenario& s);
// wait_for: the processes the task manager waits for before it resets the episode (it re-announces
// the episode to those of them other than sim_server that restart: the planners).
ChildCommand TaskManagerCommand(const scenario::Scenario& s, const RunOptions& o, const RunFiles& f,
                                const Cadence& c, const std::vector<std::string>& wait_for);
// With `state_source: estimator`: state_estimator, reading the sim's sensor messages
// (HBMPC_SENSORS) and publishing its estimate on bus::kStateEstimateChannel, which the planner then
// reads (PlannerCommand adds --state-channel) and the task manager does not.
ChildCommand EstimatorCommand(const scenario::Scenario& s, const RunOptions& o, const RunFiles& f);
// The logger recording the run into f.recording.
ChildCommand RecorderCommand(const scenario::Scenario& s, const RunOptions& o, const RunFiles& f);

// The episode's processes: services are started in this order before the task manager and stopped
// in this order after it; a service that exits while the episode runs fails the run. With
// `state_source: estimator`: planner, state_estimator, sim (with --publish-sensors), and the task
// manager waits for all three.
struct EpisodeCommands {
  std::vector<ChildCommand> services;
  ChildCommand task_manager;
};
EpisodeCommands MakeEpisodeCommands(const scenario::Scenario& s, const RunOptions& o,
                                    const RunFiles& f, const Cadence& c);

// "" when every executable the commands start is in the build; otherwise an error naming the first
// one missing, its path, and the target to build.
std::string MissingExecutable(const EpisodeCommands& commands);

// mpc_server --check-config (mpc_server/check_config.h): the cost, its parameters and, unless the
// planner is scripted, the planner and its settings, built on the scene by the binary that will
// run them.
std::vector<std::string> CheckConfigCommand(const scenario::Scenario& s, const RunOptions& o);

// The scenario error for mpc_server --check-config's answer (its exit status and output): "" when
// it fits (status 0); the refused key with the planner's or cost's reason for a "refused" line;
// otherwise what went wrong with the check itself, with its output.
std::string CheckConfigError(const scenario::Scenario& s, int status, const std::string& output);

// A number as the processes' flags take it: 17 significant digits, so that it reads back exactly.
std::string FlagNumber(double v);

}  // namespace hbmpc::launcher
