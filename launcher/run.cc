#include "launcher/run.h"

#include <spdlog/spdlog.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <nlohmann/json.hpp>
#include <numeric>
#include <optional>

#include "bus/bus.h"
#include "bus/clock.h"
#include "bus/stop_signal.h"
#include "hbmpc_msgs/episode_status_t.hpp"
#include "hbmpc_msgs/heartbeat_t.hpp"
#include "hbmpc_msgs/planner_status_t.hpp"
#include "launcher/child_process.h"
#include "model/model.h"
#include "mpc_server/planner_factory.h"
#include "task_manager/protocol.h"
#include "costs/task_cost.h"
#include "rewards/task_kind.h"

namespace hbmpc::launcher {

using scenario::Scenario;
using scenario::ScenarioError;

namespace {

std::string Num(double v) {
  std::ostringstream out;
  out.precision(17);
  out << v;
  return out.str();
}

// Refuses, before anything starts, what the processes would otherwise fail on after a 30 s wait
// for a reset that never succeeds (a Push target on a scene without the marker, a marker that
// only Push sets) or, for cost parameters, reject while the run quietly goes on with defaults.
void CheckFitsTheTask(const Scenario& s, const mjModel* model) {
  const bool needs_target = s.task == "push";
  if (needs_target != (model->nmocap > 0)) {
    throw ScenarioError(s.source + ": key 'scene': '" + s.scene + "' " +
                        (needs_target ? "has no target marker (mocap body), which task push needs"
                                      : "has a target marker (mocap body), which only task push "
                                        "uses") +
                        "; use the task's scene (scene: " + s.task + ")");
  }
  std::unique_ptr<costs::Cost> cost;
  try {
    cost = costs::MakeTaskCost(model, s.task, s.cost);
  } catch (const std::exception& e) {
    throw ScenarioError(s.source + ": key 'cost': '" + s.cost + "' does not fit task " + s.task +
                        " on scene '" + s.scene + "': " + e.what());
  }
  for (const auto& [name, value] : s.cost_parameters) {
    try {
      cost->SetParameter(name, value);
    } catch (const std::exception& e) {
      throw ScenarioError(s.source + ": key 'cost_parameters." + name + "': " + e.what());
    }
  }
  if (s.planner == "scripted") return;
  // The planner refuses bad settings only once it has started; build it here to say so first.
  try {
    mpc_server::MakePlanner(s.planner, model, s.planner_settings);
  } catch (const std::exception& e) {
    throw ScenarioError(s.source + ": key 'planner_settings' (planner " + s.planner + "): " +
                        e.what());
  }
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

// Why the recording is not the whole run, from the logger's exit status and its counts; "" when
// it is. The logger exits 1 when it dropped an event or failed a write (logger/README.md).
std::string RecordingProblem(int status, const std::string& stats_path, const std::string& logs) {
  if (status == 0) return "";
  std::string counts;
  std::ifstream in(stats_path);
  const nlohmann::json stats = nlohmann::json::parse(in, nullptr, /*allow_exceptions=*/false);
  if (stats.is_object() && stats.contains("dropped") && stats.contains("write_errors")) {
    counts = " (" + stats["dropped"].dump() + " events dropped, " + stats["write_errors"].dump() +
             " write errors)";
  }
  return "the logger exited with status " + std::to_string(status) + counts + "; see " + logs +
         "/logger.log";
}

struct Progress {
  std::optional<hbmpc_msgs::episode_status_t> status;
  double planner_ms = 0;
};

}  // namespace

int RunScenario(const Scenario& s, const RunOptions& o) {
  namespace fs = std::filesystem;
  model::ModelPtr model;
  try {
    model = model::LoadModel(model::ResolveScene(s.scene));
  } catch (const std::exception& e) {
    throw ScenarioError(s.source + ": key 'scene': " + e.what());
  }
  CheckFitsTheTask(s, model.get());
  fs::create_directories(fs::path(o.out_dir) / "logs");
  std::ofstream(fs::path(o.out_dir) / "scenario.yaml") << scenario::ToYaml(s);
  const std::string logs = (fs::path(o.out_dir) / "logs").string();
  const std::string summary_path = (fs::path(o.out_dir) / "summary.json").string();
  fs::remove(summary_path);
  // The task manager's progress, so that it can be restarted by hand mid-episode with the command
  // line in logs/task_manager.log; removed first, or a rerun into the same folder would resume.
  const std::string checkpoint_path = (fs::path(o.out_dir) / "checkpoint.json").string();
  fs::remove(checkpoint_path);

  // The protocol decides how often the sim must publish states for the task manager.
  const auto protocol = task_manager::MakeProtocol(
      task_manager::ParseProtocol(s.protocol), rewards::ParseTaskKind(s.task),
      model->opt.timestep, s.episode_seconds, s.physics_steps_per_reward);
  const bool lockstep = s.clock == "lockstep";
  const int cadence = protocol.physics_steps_per_reward;
  const int publish_every = s.publish_every > 0 ? s.publish_every : (lockstep ? cadence : 1);
  if (cadence % publish_every != 0) {
    throw ScenarioError(s.source + ": key 'publish_every': " + std::to_string(publish_every) +
                        " does not divide the reward cadence of " + std::to_string(cadence) +
                        " physics steps (the task manager scores every state at a multiple of it)");
  }

  if (s.plan_delay_steps > 0 && (!lockstep || s.planner == "scripted")) {
    throw ScenarioError(s.source + ": key 'plan_delay_steps': reproduces a planner's latency in "
                        "lockstep, so it needs clock lockstep and planner ilqg or sampling (got "
                        "clock " + s.clock + ", planner " + s.planner + "); set it to 0");
  }
  auto bin = [&](const std::string& name) { return (fs::path(o.bin_dir) / name).string(); };
  std::vector<std::string> planner_cmd;
  std::string planner_process;
  if (s.planner == "scripted") {
    planner_process = "scripted_planner";
    planner_cmd = {bin("scripted_planner"), "--lcm-url", o.lcm_url, "--scene", s.scene};
  } else {
    planner_process = "mpc_server";
    planner_cmd = {bin("mpc_server"), "--lcm-url", o.lcm_url, "--scene", s.scene,
                   "--planner", s.planner, "--mode", s.clock, "--iterations",
                   std::to_string(s.iterations), "--threads", std::to_string(s.threads),
                   "--task", s.task, "--cost", s.cost};
    if (s.latency_compensation == "off") planner_cmd.push_back("--no-latency-compensation");
    if (s.split_iteration == "on") planner_cmd.push_back("--split-iteration");
    if (s.fresh_state == "on") planner_cmd.push_back("--fresh-state");
    if (s.plan_delay_steps > 0) {
      planner_cmd.insert(planner_cmd.end(),
                         {"--plan-delay-steps", std::to_string(s.plan_delay_steps)});
    }
    for (const auto& [name, value] : s.planner_settings) {
      planner_cmd.insert(planner_cmd.end(), {"--setting", name + "=" + Num(value)});
    }
  }
  std::vector<std::string> sim_cmd = {bin("sim_server"), "--lcm-url", o.lcm_url, "--scene", s.scene,
                                      "--clock", s.clock, "--plan-every",
                                      std::to_string(s.plan_every), "--publish-every",
                                      std::to_string(publish_every)};
  sim_cmd.insert(sim_cmd.end(),
                 {"--summary-json", (fs::path(o.out_dir) / "sim_summary.json").string()});
  if (lockstep) sim_cmd.push_back("--wait-for-episode-status");
  if (s.plan_delay_steps > 0) {
    sim_cmd.insert(sim_cmd.end(), {"--plan-delay-steps", std::to_string(s.plan_delay_steps)});
  }
  if (!lockstep) sim_cmd.insert(sim_cmd.end(), {"--realtime-rate", Num(s.realtime_rate)});
  std::vector<std::string> tm_cmd = {
      bin("task_manager"), "--lcm-url", o.lcm_url, "--task", s.task, "--scene", s.scene,
      "--protocol", s.protocol, "--episode-seconds", Num(s.episode_seconds),
      "--physics-steps-per-reward", std::to_string(protocol.physics_steps_per_reward),
      "--reward-variant", s.reward_variant, "--seed", std::to_string(s.seed), "--reset-noise",
      Num(s.reset_noise), "--cost", s.cost, "--walk-speed", Num(s.walk_speed), "--clock", s.clock,
      "--wait-for", "sim_server," + planner_process, "--summary-json", summary_path,
      "--checkpoint", checkpoint_path, "--git-commit", o.git_commit};
  for (const auto& [name, value] : s.cost_parameters) {
    tm_cmd.insert(tm_cmd.end(), {"--cost-param", name + "=" + Num(value)});
  }
  if (!s.walk_schedule.empty()) {
    tm_cmd.insert(tm_cmd.end(), {"--walk-schedule", task_manager::FormatWalkSchedule(s.walk_schedule)});
  }

  bus::Bus bus(o.lcm_url);
  Progress progress;
  bus.Subscribe<hbmpc_msgs::episode_status_t>(
      "HBMPC_EPISODE_STATUS", "episode_status",
      [&](const hbmpc_msgs::episode_status_t& m) { progress.status = m; }, 1000);
  bus.Subscribe<hbmpc_msgs::planner_status_t>(
      "HBMPC_PLANNER_STATUS", "planner_status",
      [&](const hbmpc_msgs::planner_status_t& m) { progress.planner_ms = m.iteration_ms; }, 1000);

  // The logger records the whole run into DIR/run.lcmlog: started first so that it sees every
  // message, stopped last (SIGTERM: it drains and closes the log).
  std::optional<Process> recorder;
  const std::string recorder_stats = (fs::path(o.out_dir) / "logger_stats.json").string();
  fs::remove(recorder_stats);
  if (fs::exists(bin("logger"))) {
    bool recorder_up = false;
    bus.Subscribe<hbmpc_msgs::heartbeat_t>(
        "HBMPC_HEARTBEAT", "heartbeat",
        [&](const hbmpc_msgs::heartbeat_t& m) { recorder_up |= m.process == "logger"; }, 1000);
    recorder.emplace(std::vector<std::string>{bin("logger"), "--lcm-url", o.lcm_url, "record",
                                              (fs::path(o.out_dir) / "run.lcmlog").string(),
                                              "--git-commit", o.git_commit, "--config-file",
                                              (fs::path(o.out_dir) / "scenario.yaml").string(),
                                              "--seed", std::to_string(s.seed), "--stats-json",
                                              recorder_stats},
                     logs + "/logger.log");
    const double deadline = bus::MonotonicSeconds() + 5.0;
    while (!recorder_up && recorder->Running() && bus::MonotonicSeconds() < deadline) {
      bus.HandleFor(0.05);
    }
    if (!recorder_up) spdlog::warn("hbmpc run: the logger did not report; see {}/logger.log", logs);
  } else {
    spdlog::warn("hbmpc run: no logger executable in {}; the run is not recorded", o.bin_dir);
  }
  Process planner(planner_cmd, logs + "/" + planner_process + ".log");
  Process sim(sim_cmd, logs + "/sim_server.log");
  Process manager(tm_cmd, logs + "/task_manager.log");
  const double started = bus::MonotonicSeconds();
  const bool tty = isatty(STDERR_FILENO) != 0;
  double printed = 0;
  std::string failure;
  std::optional<int> manager_status;
  while (!manager_status) {
    bus.HandleFor(0.05);
    manager_status = manager.Wait(0.0);
    if (manager_status) break;
    const double now = bus::MonotonicSeconds();
    if (!sim.Running()) failure = "sim_server exited early; see " + logs + "/sim_server.log";
    if (!planner.Running()) {
      failure = planner_process + " exited early; see " + logs + "/" + planner_process + ".log";
    }
    if (s.timeout_seconds > 0 && now - started > s.timeout_seconds) {
      failure = "the run exceeded timeout_seconds (" + Num(s.timeout_seconds) + " s)";
    }
    if (bus::StopRequested()) failure = "interrupted";
    if (!failure.empty()) break;
    // On a terminal one line is redrawn; in a log a line is appended every few seconds.
    if (o.progress && progress.status && now - printed > (tty ? 0.5 : 5.0)) {
      const auto& st = *progress.status;
      const double sim_t = static_cast<double>(st.utime) * 1e-6;
      std::fprintf(stderr, "%s[%s %s %s] t %.2f s  step %lld/%lld  score %.1f  rtf %.2f  planner %.1f ms%s",
                   tty ? "\r" : "",
                   s.task.c_str(), s.planner.c_str(), s.clock.c_str(), sim_t,
                   static_cast<long long>(st.env_step), static_cast<long long>(st.num_env_steps),
                   st.score, sim_t / (now - started), progress.planner_ms, tty ? "   " : "\n");
      printed = now;
    }
  }
  if (o.progress && tty && printed > 0) std::fprintf(stderr, "\n");
  // Stop in order: the task manager (it owns the episode), then the planner, then the sim.
  if (!manager_status) manager_status = manager.Stop();
  planner.Stop();
  sim.Stop();
  // A log that lost events is still a log of the episode, and the episode's result stands (exit 0
  // when it ran): say so, and mark the summary, rather than fail a run whose score is right.
  std::string recording_problem = "no logger executable";  // warned about at the start
  if (recorder) {
    recording_problem = RecordingProblem(recorder->Stop(10.0), recorder_stats, logs);
    if (!recording_problem.empty()) {
      spdlog::warn("hbmpc run: {}/run.lcmlog is not a complete recording of the run: {}", o.out_dir,
                   recording_problem);
    }
  }
  if (!failure.empty()) {
    spdlog::error("hbmpc run: {}", failure);
    return 1;
  }
  if (*manager_status != 0 || !fs::exists(summary_path)) {
    spdlog::error("hbmpc run: the episode could not be carried out (task_manager exit {}); see {}",
                  *manager_status, logs + "/task_manager.log");
    return 1;
  }
  AddToSummary(summary_path, "recording_complete", recording_problem.empty());
  return 0;
}

}  // namespace hbmpc::launcher
