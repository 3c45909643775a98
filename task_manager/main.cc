// task_manager: owns one episode on an LCM bus — resets and starts the sim, scores the state
// stream with the HumanoidBench rewards under a protocol, re-spawns Push targets, ends the episode
// and writes its summary.

#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <fstream>
#include <iostream>

#include "bus/bus.h"
#include "bus/channels.h"
#include "bus/logging.h"
#include "bus/name_value_flag.h"
#include "bus/stop_signal.h"
#include "model/model.h"
#include "model/mujoco_log.h"
#include "realtime_resources/flags.h"
#include "task_manager/protocol.h"
#include "task_manager/server.h"
#include "task_manager/summary_json.h"

int main(int argc, char** argv) {
  using namespace hbmpc;
  CLI::App app{"task_manager: runs and scores one HumanoidBench episode on an LCM bus"};
  std::string scene, task = "stand", protocol = "humanoidbench", reward_variant = "humanoidbench";
  double episode_seconds = 0;
  int physics_steps_per_reward = 0;
  int64_t seed = 0;
  std::string wait_for = "sim_server";
  std::string summary_path, git_commit;
  std::string lcm_url;
  bus::Channels channels;
  task_manager::TaskManagerConfig config;
  app.add_option("--task", task, "stand | walk | push")->capture_default_str();
  app.add_option("--scene", scene, "scene the sim runs (default: the task's)");
  app.add_option("--protocol", protocol, "humanoidbench | paper | extended")->capture_default_str();
  app.add_option("--reward-variant", reward_variant, "humanoidbench | mjpc_port")
      ->capture_default_str();
  app.add_option("--episode-seconds", episode_seconds, "episode length (0: the protocol's)")
      ->capture_default_str();
  app.add_option("--physics-steps-per-reward", physics_steps_per_reward,
                 "reward cadence (0: the protocol's)")
      ->capture_default_str();
  app.add_option("--seed", seed, "reset-noise and target seed")->capture_default_str();
  app.add_option("--episode-id", config.episode_id)->capture_default_str();
  app.add_option("--reset-noise", config.reset_noise)->capture_default_str();
  app.add_option("--cost", config.cost, "cost variant the planner is told: shaped | hb")
      ->capture_default_str();
  std::vector<std::string> cost_params;
  app.add_option("--cost-param", cost_params, "cost parameter name=value sent with the reset");
  app.add_option("--walk-speed", config.episode.walk_speed, "Walk target speed (m/s)")
      ->capture_default_str();
  std::string walk_schedule;
  app.add_option("--walk-schedule", walk_schedule,
                 "Walk goals over time, TIME:SPEED:DIRECTION,... (s, m/s, degrees), e.g. "
                 "0:1:0,8:0.6:30 (extended protocol; overrides --walk-speed)");
  app.add_option("--clock", config.clock, "the sim's clock, for the report")->capture_default_str();
  app.add_option("--wait-for", wait_for, "comma-separated processes that must be up first")
      ->capture_default_str();
  app.add_option("--ready-timeout", config.ready_timeout_s)->capture_default_str();
  app.add_option("--summary-json", summary_path, "write the episode summary here");
  app.add_option("--checkpoint", config.checkpoint_path,
                 "save the episode's progress here after every protocol step; started again with "
                 "the same flags, the task manager resumes the episode from it");
  app.add_option("--git-commit", git_commit, "recorded in the summary");
  realtime_resources::Flags realtime_flags;
  realtime_resources::AddFlags(&app, &realtime_flags);
  bus::AddBusFlags(&app, &lcm_url, &channels);
  CLI11_PARSE(app, argc, argv);
  bus::LogToStderr("task_manager");
  model::RouteMuJoCoMessagesToLog();
  // Logged so that an operator can restart the task manager as it was (see --checkpoint).
  std::string command_line;
  for (int i = 0; i < argc; ++i) {
    const std::string arg = argv[i];
    constexpr const char* kShellSpecial = " \t'\"$?*&;|<>()[]{}!#~";
    const bool quote = arg.empty() || arg.find_first_of(kShellSpecial) != std::string::npos;
    command_line += (i ? " " : "") + (quote ? "'" + arg + "'" : arg);
  }
  spdlog::info("command line: {}", command_line);

  try {
    const realtime_resources::Request resources = realtime_resources::ParseFlags(realtime_flags);
    const realtime_resources::Granted granted = realtime_resources::ApplyAndWarn(resources);
    realtime_resources::LogReport("task_manager", resources, granted, /*threads=*/true);
    config.episode.task = rewards::ParseTaskKind(task);
    config.episode.reward_variant = rewards::ParseRewardVariant(reward_variant);
    config.episode.seed = static_cast<uint64_t>(seed);
    if (!walk_schedule.empty()) {
      config.episode.walk_schedule = task_manager::ParseWalkSchedule(walk_schedule);
      if (protocol != "extended") {
        throw std::invalid_argument("--walk-schedule needs --protocol extended");
      }
    }
    config.cost_parameters = bus::ParseNameValueFlags("--cost-param", cost_params);
    config.wait_for.clear();
    for (size_t start = 0; start <= wait_for.size();) {
      const size_t comma = std::min(wait_for.find(',', start), wait_for.size());
      if (comma > start) config.wait_for.push_back(wait_for.substr(start, comma - start));
      start = comma + 1;
    }
    model::ModelPtr model = model::LoadModel(model::ResolveScene(scene.empty() ? task : scene));
    config.physics_timestep = model->opt.timestep;
    config.episode.protocol =
        task_manager::MakeProtocol(task_manager::ParseProtocol(protocol), config.episode.task,
                                   model->opt.timestep, episode_seconds, physics_steps_per_reward);
    bus::Bus bus(lcm_url);
    bus::InstallStopSignals();
    task_manager::TaskManager manager(config, channels, &bus, model.get());
    const int code = manager.Run();
    const auto summary =
        task_manager::SummaryToJson(config, manager.episode(), manager.report(), git_commit);
    if (summary_path.empty()) {
      std::cout << summary.dump() << std::endl;
    } else {
      std::ofstream(summary_path) << summary.dump(2) << "\n";
    }
    return code;
  } catch (const std::exception& e) {
    spdlog::error("task_manager: {}", e.what());
    return 2;
  }
}
