#include "launcher/run_commands.h"

#include <filesystem>
#include <optional>
#include <sstream>

#include "bus/channels.h"
#include "disturbances/spec_json.h"
#include "plant/plant.h"
#include "rewards/task_kind.h"
#include "sensors/noise.h"
#include "task_manager/protocol.h"
#include "task_manager/walk_schedule.h"

namespace hbmpc::launcher {
namespace {

namespace fs = std::filesystem;
using scenario::Scenario;
using scenario::ScenarioError;

std::string In(const std::string& dir, const std::string& name) {
  return (fs::path(dir) / name).string();
}

void Append(std::vector<std::string>* argv, std::initializer_list<std::string> args) {
  argv->insert(argv->end(), args);
}

// A realtime process's --priority, --cpus and --lock-memory: none by default, so that a run that
// asks for nothing starts its processes as it always did.
void AppendResources(std::vector<std::string>* argv, const realtime_resources::Request& r) {
  if (r.priority.kind != realtime_resources::Priority::Kind::kNone) {
    Append(argv, {"--priority", realtime_resources::ToString(r.priority)});
  }
  if (!r.cpus.empty()) Append(argv, {"--cpus", realtime_resources::FormatCpuList(r.cpus)});
  if (r.lock_memory) argv->push_back("--lock-memory");
}

}  // namespace

RunFiles::RunFiles(const std::string& dir)
    : out_dir(dir),
      logs(In(dir, "logs")),
      scenario_yaml(In(dir, "scenario.yaml")),
      summary(In(dir, "summary.json")),
      checkpoint(In(dir, "checkpoint.json")),
      sim_summary(In(dir, "sim_summary.json")),
      recording(In(dir, "run.lcmlog")),
      recorder_stats(In(dir, "logger_stats.json")),
      estimation_trace(In(dir, "estimation_trace.json")) {}

std::string FlagNumber(double v) {
  std::ostringstream out;
  out.precision(17);
  out << v;
  return out.str();
}

Cadence ResolveCadence(const Scenario& s, double physics_timestep) {
  const auto protocol = task_manager::MakeProtocol(task_manager::ParseProtocol(s.protocol),
                                                   rewards::ParseTaskKind(s.task), physics_timestep,
                                                   s.episode_seconds, s.physics_steps_per_reward);
  const bool lockstep = s.clock == "lockstep";
  Cadence c;
  c.physics_steps_per_reward = protocol.physics_steps_per_reward;
  c.publish_every =
      s.publish_every > 0 ? s.publish_every : (lockstep ? c.physics_steps_per_reward : 1);
  if (c.physics_steps_per_reward % c.publish_every != 0) {
    throw ScenarioError(s.source + ": key 'publish_every': " + std::to_string(c.publish_every) +
                        " does not divide the reward cadence of " +
                        std::to_string(c.physics_steps_per_reward) +
                        " physics steps (the task manager scores every state at a multiple of it)");
  }
  if (s.plan_delay_steps > 0 && (!lockstep || s.planner == "scripted")) {
    throw ScenarioError(s.source +
                        ": key 'plan_delay_steps': reproduces a planner's latency in "
                        "lockstep, so it needs clock lockstep and planner ilqg or sampling (got "
                        "clock " +
                        s.clock + ", planner " + s.planner + "); set it to 0");
  }
  return c;
}

bool OnEstimates(const Scenario& s) { return s.state_source == "estimator"; }

ChildCommand PlannerCommand(const Scenario& s, const RunOptions& o, const RunFiles& f) {
  if (s.planner == "scripted") {
    ChildCommand c{"scripted_planner",
                   {In(o.bin_dir, "scripted_planner"), "--lcm-url", o.lcm_url, "--scene", s.scene},
                   In(f.logs, "scripted_planner.log")};
    if (OnEstimates(s)) Append(&c.argv, {"--state-channel", bus::kStateEstimateChannel});
    return c;
  }
  ChildCommand c{
      "mpc_server",
      {In(o.bin_dir, "mpc_server"), "--lcm-url", o.lcm_url, "--scene", s.scene, "--planner",
       s.planner, "--mode", s.clock, "--iterations", std::to_string(s.iterations), "--threads",
       std::to_string(s.threads), "--task", s.task, "--cost", s.cost},
      In(f.logs, "mpc_server.log")};
  if (s.latency_compensation == "off") c.argv.push_back("--no-latency-compensation");
  if (s.split_iteration == "on") c.argv.push_back("--split-iteration");
  if (s.fresh_state == "on") c.argv.push_back("--fresh-state");
  if (s.plan_delay_steps > 0) {
    Append(&c.argv, {"--plan-delay-steps", std::to_string(s.plan_delay_steps)});
  }
  for (const auto& [name, value] : s.planner_settings) {
    Append(&c.argv, {"--setting", name + "=" + FlagNumber(value)});
  }
  if (!s.planner_model.IsDefault()) {
    Append(&c.argv, {"--planner-model", plant::Describe(s.planner_model).dump()});
  }
  AppendResources(&c.argv, s.realtime_resources.planner);
  if (s.plan_budget_ms > 0) Append(&c.argv, {"--plan-budget-ms", FlagNumber(s.plan_budget_ms)});
  // No flag on the truth, so that a run on it starts the planner as it always did.
  if (OnEstimates(s)) Append(&c.argv, {"--state-channel", bus::kStateEstimateChannel});
  return c;
}

ChildCommand EstimatorCommand(const Scenario& s, const RunOptions& o, const RunFiles& f) {
  const bus::Channels defaults;
  return {"state_estimator",
          {In(o.bin_dir, "state_estimator"), "--lcm-url", o.lcm_url, "--scene", s.scene,
           "--sensors-channel", defaults.sensors, "--state-channel", bus::kStateEstimateChannel},
          In(f.logs, "state_estimator.log")};
}

ChildCommand SimCommand(const Scenario& s, const RunOptions& o, const RunFiles& f,
                        const Cadence& cadence) {
  const bool lockstep = s.clock == "lockstep";
  ChildCommand c{
      "sim_server",
      {In(o.bin_dir, "sim_server"), "--lcm-url", o.lcm_url, "--scene", s.scene, "--clock", s.clock,
       "--plan-every", std::to_string(s.plan_every), "--publish-every",
       std::to_string(cadence.publish_every), "--summary-json", f.sim_summary},
      In(f.logs, "sim_server.log")};
  if (lockstep) c.argv.push_back("--wait-for-episode-status");
  if (s.plan_delay_steps > 0) {
    Append(&c.argv, {"--plan-delay-steps", std::to_string(s.plan_delay_steps)});
  }
  if (!lockstep) Append(&c.argv, {"--realtime-rate", FlagNumber(s.realtime_rate)});
  // The sim's alone: the planner keeps the shipped scene. No flag without a plant, so that a
  // nominal run's sim is what it always was.
  if (!s.plant.IsDefault()) Append(&c.argv, {"--plant", plant::Describe(s.plant).dump()});
  if (!s.plant_randomization.IsEmpty()) {
    Append(&c.argv, {"--plant-randomization", plant::Describe(s.plant_randomization).dump()});
  }
  AppendResources(&c.argv, s.realtime_resources.sim);
  if (!s.disturbances.IsEmpty()) {
    Append(&c.argv, {"--disturbances", disturbances::Describe(s.disturbances).dump()});
  }
  // No flag without the keys, so that a run without sensors steps and publishes as it always did;
  // the estimator needs them, with the default noise unless sensor_noise says otherwise.
  if (s.sensor_noise || OnEstimates(s)) c.argv.push_back("--publish-sensors");
  if (s.sensor_noise) {
    Append(&c.argv, {"--sensor-noise", sensors::Describe(*s.sensor_noise).dump()});
  }
  return c;
}

std::string ScenarioFileText(const Scenario& s) {
  std::string text = scenario::ToYaml(s);
  if (s.plant.IsDefault() && s.plant_randomization.IsEmpty()) return text;
  // A comment keeps the file a scenario (the logger's copy is read back as one) while the log's
  // run metadata carries every value the sim draws.
  return text + "# The plant sim_server draws for this run's episode (seed " +
         std::to_string(s.seed) +
         "): plant_randomization drawn on top of plant, every value (plant/README.md).\n"
         "# plant_drawn: " +
         plant::Describe(scenario::DrawnPlant(s)).dump() + "\n";
}

ChildCommand TaskManagerCommand(const Scenario& s, const RunOptions& o, const RunFiles& f,
                                const Cadence& cadence, const std::vector<std::string>& wait_for) {
  std::string waits;
  for (const std::string& name : wait_for) waits += (waits.empty() ? "" : ",") + name;
  ChildCommand c{"task_manager",
                 {In(o.bin_dir, "task_manager"),
                  "--lcm-url",
                  o.lcm_url,
                  "--task",
                  s.task,
                  "--scene",
                  s.scene,
                  "--protocol",
                  s.protocol,
                  "--episode-seconds",
                  FlagNumber(s.episode_seconds),
                  "--physics-steps-per-reward",
                  std::to_string(cadence.physics_steps_per_reward),
                  "--reward-variant",
                  s.reward_variant,
                  "--seed",
                  std::to_string(s.seed),
                  "--reset-noise",
                  FlagNumber(s.reset_noise),
                  "--cost",
                  s.cost,
                  "--walk-speed",
                  FlagNumber(s.walk_speed),
                  "--clock",
                  s.clock,
                  "--wait-for",
                  waits,
                  "--summary-json",
                  f.summary,
                  "--checkpoint",
                  f.checkpoint,
                  "--git-commit",
                  o.git_commit},
                 In(f.logs, "task_manager.log")};
  for (const auto& [name, value] : s.cost_parameters) {
    Append(&c.argv, {"--cost-param", name + "=" + FlagNumber(value)});
  }
  if (!s.walk_schedule.empty()) {
    Append(&c.argv, {"--walk-schedule", task_manager::FormatWalkSchedule(s.walk_schedule)});
  }
  AppendResources(&c.argv, s.realtime_resources.task_manager);
  return c;
}

ChildCommand RecorderCommand(const Scenario& s, const RunOptions& o, const RunFiles& f) {
  return {"logger",
          {In(o.bin_dir, "logger"), "--lcm-url", o.lcm_url, "record", f.recording, "--git-commit",
           o.git_commit, "--config-file", f.scenario_yaml, "--seed", std::to_string(s.seed),
           "--stats-json", f.recorder_stats},
          In(f.logs, "logger.log")};
}

EpisodeCommands MakeEpisodeCommands(const Scenario& s, const RunOptions& o, const RunFiles& f,
                                    const Cadence& c) {
  EpisodeCommands e;
  const ChildCommand planner = PlannerCommand(s, o, f);
  if (OnEstimates(s)) {
    // The estimator before the sim, so that it hears the first sensor messages.
    e.services = {planner, EstimatorCommand(s, o, f), SimCommand(s, o, f, c)};
    e.task_manager =
        TaskManagerCommand(s, o, f, c, {"sim_server", "state_estimator", planner.name});
  } else {
    e.services = {planner, SimCommand(s, o, f, c)};
    e.task_manager = TaskManagerCommand(s, o, f, c, {"sim_server", planner.name});
  }
  return e;
}

std::string MissingExecutable(const EpisodeCommands& commands) {
  std::vector<const ChildCommand*> all;
  for (const ChildCommand& c : commands.services) all.push_back(&c);
  all.push_back(&commands.task_manager);
  for (const ChildCommand* c : all) {
    const std::string& path = c->argv.front();
    if (fs::exists(path)) continue;
    std::string why = "the run needs " + c->name + ", and there is no " + path;
    if (c->name == "state_estimator") why += " (state_source: estimator starts it)";
    return why + "; build it: cmake --build build --target " + c->name;
  }
  return "";
}

std::vector<std::string> CheckConfigCommand(const Scenario& s, const RunOptions& o) {
  const bool mpc = s.planner != "scripted";
  std::vector<std::string> argv = {In(o.bin_dir, "mpc_server"),
                                   "--scene",
                                   s.scene,
                                   "--task",
                                   s.task,
                                   "--cost",
                                   s.cost,
                                   "--check-config",
                                   mpc ? "all" : "cost"};
  for (const auto& [name, value] : s.cost_parameters) {
    Append(&argv, {"--cost-param", name + "=" + FlagNumber(value)});
  }
  if (mpc) {
    Append(&argv, {"--planner", s.planner});
    for (const auto& [name, value] : s.planner_settings) {
      Append(&argv, {"--setting", name + "=" + FlagNumber(value)});
    }
    if (!s.planner_model.IsDefault()) {
      Append(&argv, {"--planner-model", plant::Describe(s.planner_model).dump()});
    }
  }
  return argv;
}

std::string CheckConfigError(const Scenario& s, int status, const std::string& output) {
  if (status == 0) return "";
  // The answer is the last thing mpc_server prints, from the start of a line to the end (a reason
  // may run over several lines: the sensors a cost misses, one a line).
  auto refused = [&](const std::string& flag) -> std::optional<std::string> {
    const std::string prefix = "refused " + flag;
    for (size_t at = output.find(prefix); at != std::string::npos;
         at = output.find(prefix, at + 1)) {
      if (at != 0 && output[at - 1] != '\n') continue;
      std::string rest = output.substr(at + prefix.size());
      while (!rest.empty() && rest.back() == '\n') rest.pop_back();
      return rest;
    }
    return std::nullopt;
  };
  if (status == 2) {
    // Longest flag first: "--cost" is a prefix of "--cost-param".
    if (const auto rest = refused("--cost-param ")) {
      const size_t colon = rest->find(": ");
      if (colon != std::string::npos) {
        return s.source + ": key 'cost_parameters." + rest->substr(0, colon) +
               "': " + rest->substr(colon + 2);
      }
    }
    if (const auto rest = refused("--cost: ")) {
      return s.source + ": key 'cost': '" + s.cost + "' does not fit task " + s.task +
             " on scene '" + s.scene + "': " + *rest;
    }
    if (const auto rest = refused("--setting: ")) {
      return s.source + ": key 'planner_settings' (planner " + s.planner + "): " + *rest;
    }
  }
  return s.source + ": the settings could not be checked (mpc_server --check-config exited with " +
         "status " + std::to_string(status) + "):\n" + output;
}

}  // namespace hbmpc::launcher
