#include "launcher/run.h"

#include <spdlog/spdlog.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>

#include "bus/bus.h"
#include "bus/clock.h"
#include "bus/stop_signal.h"
#include "hbmpc_msgs/episode_status_t.hpp"
#include "hbmpc_msgs/heartbeat_t.hpp"
#include "hbmpc_msgs/planner_status_t.hpp"
#include "launcher/child_process.h"
#include "launcher/progress_line.h"
#include "launcher/run_commands.h"
#include "logger/decoded_log.h"
#include "logger/estimation_error.h"
#include "model/model.h"
#include "plant/plant.h"
#include "realtime_resources/realtime_resources.h"

namespace hbmpc::launcher {

using scenario::Scenario;
using scenario::ScenarioError;

namespace {

namespace fs = std::filesystem;

// A check of the settings that finds nothing wrong answers in well under a second; this only
// bounds a check that hangs.
constexpr double kCheckConfigTimeoutS = 60;

model::ModelPtr LoadScene(const Scenario& s) {
  try {
    return model::LoadModel(model::ResolveScene(s.scene));
  } catch (const std::exception& e) {
    throw ScenarioError(s.source + ": key 'scene': " + e.what());
  }
}

// Refuses, before anything starts, what the processes would otherwise fail on after a 30 s wait
// for a reset that never succeeds (a Push target on a scene without the marker, a marker that
// only Push sets) or, for cost parameters, reject while the run quietly goes on with defaults.
// The cost and the planner are built by mpc_server itself (--check-config), so the check is the
// one the run's planner makes, and the launcher links neither.
void CheckFitsTheTask(const Scenario& s, const mjModel* model, const RunOptions& o) {
  const bool needs_target = s.task == "push";
  if (needs_target != (model->nmocap > 0)) {
    throw ScenarioError(s.source + ": key 'scene': '" + s.scene + "' " +
                        (needs_target ? "has no target marker (mocap body), which task push needs"
                                      : "has a target marker (mocap body), which only task push "
                                        "uses") +
                        "; use the task's scene (scene: " + s.task + ")");
  }
  const Finished check = RunToEnd(CheckConfigCommand(s, o), kCheckConfigTimeoutS);
  const std::string error = CheckConfigError(s, check.status, check.output);
  if (!error.empty()) throw ScenarioError(error);
}

// DIR/logs and DIR/scenario.yaml, and no file of an earlier run in the same folder that a process
// would read as this run's: its summary, its checkpoint (the task manager would resume it), the
// logger's counts.
void PrepareOutput(const Scenario& s, const RunFiles& f) {
  fs::create_directories(f.logs);
  std::ofstream(f.scenario_yaml) << ScenarioFileText(s);
  fs::remove(f.summary);
  fs::remove(f.checkpoint);
  fs::remove(f.recorder_stats);
}

// What the launcher hears on the run's bus: the task manager's statuses and the planner's timing
// for the progress line, and whether the logger is up.
struct Watch {
  explicit Watch(bus::Bus* bus) {
    bus->Subscribe<hbmpc_msgs::episode_status_t>(
        "HBMPC_EPISODE_STATUS", "episode_status",
        [this](const hbmpc_msgs::episode_status_t& m) { status = m; }, 1000);
    bus->Subscribe<hbmpc_msgs::planner_status_t>(
        "HBMPC_PLANNER_STATUS", "planner_status",
        [this](const hbmpc_msgs::planner_status_t& m) { planner_ms = m.iteration_ms; }, 1000);
  }
  void WatchForTheLogger(bus::Bus* bus) {
    bus->Subscribe<hbmpc_msgs::heartbeat_t>(
        "HBMPC_HEARTBEAT", "heartbeat",
        [this](const hbmpc_msgs::heartbeat_t& m) { recorder_up |= m.process == "logger"; }, 1000);
  }

  std::optional<hbmpc_msgs::episode_status_t> status;
  double planner_ms = 0;
  bool recorder_up = false;
};

// The logger, started first so that it sees every message (and waited for, up to 5 s, until its
// heartbeat shows it subscribed), stopped last. None when the build has no logger: the run goes on
// unrecorded.
std::unique_ptr<Process> StartRecorder(const Scenario& s, const RunOptions& o, const RunFiles& f,
                                       bus::Bus* bus, Watch* watch) {
  const ChildCommand command = RecorderCommand(s, o, f);
  if (!fs::exists(command.argv.front())) {
    spdlog::warn("hbmpc run: no logger executable in {}; the run is not recorded", o.bin_dir);
    return nullptr;
  }
  watch->WatchForTheLogger(bus);
  auto recorder = std::make_unique<Process>(command.argv, command.log);
  const double deadline = bus::MonotonicSeconds() + 5.0;
  while (!watch->recorder_up && recorder->Running() && bus::MonotonicSeconds() < deadline) {
    bus->HandleFor(0.05);
  }
  if (!watch->recorder_up) {
    spdlog::warn("hbmpc run: the logger did not report; see {}", command.log);
  }
  return recorder;
}

struct Started {
  ChildCommand command;
  std::unique_ptr<Process> process;
};

struct EpisodeEnd {
  std::optional<int> manager_status;  // none: the run was cut short (see failure)
  std::string failure;
};

// Runs the bus until the task manager exits, a service exits early, the run times out or a stop
// is requested, drawing the progress line meanwhile.
EpisodeEnd WaitForEpisode(const Scenario& s, const RunOptions& o, bus::Bus* bus, const Watch& watch,
                          Process* manager, std::vector<Started>* services) {
  const double started = bus::MonotonicSeconds();
  const bool tty = isatty(STDERR_FILENO) != 0;
  double printed = 0;
  EpisodeEnd end;
  while (true) {
    bus->HandleFor(0.05);
    end.manager_status = manager->Wait(0.0);
    if (end.manager_status) break;
    const double now = bus::MonotonicSeconds();
    for (Started& service : *services) {
      if (!service.process->Running()) {
        end.failure = service.command.name + " exited early; see " + service.command.log;
        break;
      }
    }
    if (s.timeout_seconds > 0 && now - started > s.timeout_seconds) {
      end.failure = "the run exceeded timeout_seconds (" + FlagNumber(s.timeout_seconds) + " s)";
    }
    if (bus::StopRequested()) end.failure = "interrupted";
    if (!end.failure.empty()) break;
    // On a terminal one line is redrawn; in a log a line is appended every few seconds.
    if (o.progress && watch.status && now - printed > (tty ? 0.5 : 5.0)) {
      std::fputs(ProgressLine(s, *watch.status, watch.planner_ms, now - started, tty).c_str(),
                 stderr);
      printed = now;
    }
  }
  if (o.progress && tty && printed > 0) std::fprintf(stderr, "\n");
  return end;
}

// Why the recording is not the whole run, from the logger's exit status and its counts; "" when
// it is. The logger exits 1 when it dropped an event or failed a write (logger/README.md).
std::string RecordingProblem(int status, const RunFiles& f) {
  if (status == 0) return "";
  std::string counts;
  std::ifstream in(f.recorder_stats);
  const nlohmann::json stats = nlohmann::json::parse(in, nullptr, /*allow_exceptions=*/false);
  if (stats.is_object() && stats.contains("dropped") && stats.contains("write_errors")) {
    counts = " (" + stats["dropped"].dump() + " events dropped, " + stats["write_errors"].dump() +
             " write errors)";
  }
  return "the logger exited with status " + std::to_string(status) + counts + "; see " + f.logs +
         "/logger.log";
}

// Adds a field of the launcher's own to the task manager's summary. Written beside it and renamed
// over it, so that a reader (hbmpc eval resuming) never sees half a file.
void AddToSummary(const std::string& path, const std::string& key, const nlohmann::json& value) {
  nlohmann::json summary;
  {
    std::ifstream in(path);
    summary = nlohmann::json::parse(in);
  }
  summary[key] = value;
  const std::string tmp = path + ".tmp";
  std::ofstream(tmp) << summary.dump(2) << "\n";
  std::filesystem::rename(tmp, path);
}

// The plant the sim applied (sim_summary.json, written as it exits) into summary.json: the sim's
// own report is exact by construction, where a second draw elsewhere would be exact only as long
// as every input matched. Warns if it is not the plant scenario.yaml announced.
void AddPlantToSummary(const Scenario& s, const RunFiles& f) {
  std::ifstream in(f.sim_summary);
  const nlohmann::json sim = nlohmann::json::parse(in, nullptr, /*allow_exceptions=*/false);
  if (!sim.is_object() || !sim.contains("plant")) {
    spdlog::warn("hbmpc run: {} does not report the plant; summary.json has none", f.sim_summary);
    return;
  }
  if (const nlohmann::json announced = plant::Describe(scenario::DrawnPlant(s));
      sim["plant"] != announced) {
    spdlog::warn("hbmpc run: the sim reports the plant {}, not the {} scenario.yaml announced",
                 sim["plant"].dump(), announced.dump());
  }
  AddToSummary(f.summary, "plant", sim["plant"]);
  AddToSummary(f.summary, "plant_randomization",
               sim.value("plant_randomization", nlohmann::json()));
}

// What each realtime process asked for and got, from the report it logged at start-up.
void AddResourcesToSummary(const RunFiles& f, const EpisodeCommands& commands) {
  nlohmann::json reports = nlohmann::json::object();
  std::vector<const ChildCommand*> processes;
  for (const ChildCommand& c : commands.services) processes.push_back(&c);
  processes.push_back(&commands.task_manager);
  for (const ChildCommand* c : processes) {
    std::ifstream in(c->log);
    const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    const nlohmann::json report = realtime_resources::FindReport(text);
    if (report.is_null()) spdlog::warn("hbmpc run: {} has no realtime resources report", c->log);
    reports[c->name] = report;
  }
  AddToSummary(f.summary, "realtime_resources", reports);
}

// With state_source: estimator, the estimate's error against the sim's truth, from the run's log
// (the only place both streams are; the task manager reads the truth alone): summary.json's
// estimation_error, and DIR/estimation_trace.json for the eval report's plot.
void AddEstimationToSummary(const RunFiles& f, const mjModel* m) {
  try {
    if (!fs::exists(f.recording)) {
      spdlog::warn("hbmpc run: no {}: summary.json has no estimation_error", f.recording);
      return;
    }
    const logger::DecodedLog log = logger::LoadLog(f.recording, bus::Channels{});
    const std::optional<logger::EstimationError> error = logger::EstimationErrorFromLog(log, m);
    if (!error) {
      spdlog::warn("hbmpc run: {} has no estimate on {}: summary.json has no estimation_error",
                   f.recording, bus::kStateEstimateChannel);
      return;
    }
    AddToSummary(f.summary, "estimation_error", logger::ToJson(*error));
    std::ofstream(f.estimation_trace)
        << logger::ToJson(logger::EstimationTraceFromLog(log, m)) << "\n";
  } catch (const std::exception& e) {
    spdlog::warn("hbmpc run: the estimation error could not be measured from {}: {}", f.recording,
                 e.what());
  }
}

}  // namespace

int RunScenario(const Scenario& s, const RunOptions& o) {
  const model::ModelPtr model = LoadScene(s);
  scenario::CheckPlantFitsScene(s, model.get());
  scenario::CheckCpusFitThisMachine(s);
  scenario::CheckDisturbancesFitScene(s, model.get());
  CheckFitsTheTask(s, model.get(), o);
  const Cadence cadence = ResolveCadence(s, model->opt.timestep);
  const RunFiles files(o.out_dir);
  const EpisodeCommands commands = MakeEpisodeCommands(s, o, files, cadence);
  // Before anything is created or started: a run without one of its processes cannot be carried
  // out.
  if (const std::string missing = MissingExecutable(commands); !missing.empty()) {
    spdlog::error("hbmpc run: {}", missing);
    return 1;
  }
  PrepareOutput(s, files);

  bus::Bus bus(o.lcm_url);
  Watch watch(&bus);
  const std::unique_ptr<Process> recorder = StartRecorder(s, o, files, &bus, &watch);
  std::vector<Started> services;
  for (const ChildCommand& c : commands.services) {
    services.push_back({c, std::make_unique<Process>(c.argv, c.log)});
  }
  Process manager(commands.task_manager.argv, commands.task_manager.log);
  EpisodeEnd end = WaitForEpisode(s, o, &bus, watch, &manager, &services);

  // Stop in order: the task manager (it owns the episode), then the services as they started.
  if (!end.manager_status) end.manager_status = manager.Stop();
  for (Started& service : services) service.process->Stop();
  // A log that lost events is still a log of the episode, and the episode's result stands (exit 0
  // when it ran): say so, and mark the summary, rather than fail a run whose score is right.
  std::string recording_problem = "no logger executable";  // warned about at the start
  if (recorder) {
    recording_problem = RecordingProblem(recorder->Stop(10.0), files);
    if (!recording_problem.empty()) {
      spdlog::warn("hbmpc run: {}/run.lcmlog is not a complete recording of the run: {}", o.out_dir,
                   recording_problem);
    }
  }
  if (!end.failure.empty()) {
    spdlog::error("hbmpc run: {}", end.failure);
    return 1;
  }
  if (*end.manager_status != 0 || !fs::exists(files.summary)) {
    spdlog::error("hbmpc run: the episode could not be carried out (task_manager exit {}); see {}",
                  *end.manager_status, commands.task_manager.log);
    return 1;
  }
  AddToSummary(files.summary, "recording_complete", recording_problem.empty());
  AddToSummary(files.summary, "state_source", s.state_source);
  if (s.state_source == "estimator") AddEstimationToSummary(files, model.get());
  if (!s.plant.IsDefault() || !s.plant_randomization.IsEmpty()) AddPlantToSummary(s, files);
  // The model the planner planned on, where it was not the shipped scene (mpc_server logs the
  // same spec as it starts).
  if (!s.planner_model.IsDefault()) {
    AddToSummary(files.summary, "planner_model", plant::Describe(s.planner_model));
  }
  if (!s.realtime_resources.IsDefault()) AddResourcesToSummary(files, commands);
  return 0;
}

}  // namespace hbmpc::launcher
