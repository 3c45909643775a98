// sim_server: MuJoCo physics on an LCM bus. Steps the scene at its timestep, applies the latest
// accepted plan at every physics step, publishes states and heartbeats; driven by episode commands.

#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <cstdio>
#include <fstream>
#include <iostream>

#include "bus/bus.h"
#include "bus/channels.h"
#include "bus/json_flag.h"
#include "bus/logging.h"
#include "bus/stop_signal.h"
#include "disturbances/spec_json.h"
#include "model/model.h"
#include "model/mujoco_log.h"
#include "plant/plant.h"
#include "realtime_resources/flags.h"
#include "sensors/noise.h"
#include "sim_server/server.h"
#include "sim_server/simulation.h"
#include "sim_server/summary_json.h"

int main(int argc, char** argv) {
  using namespace hbmpc;
  CLI::App app{"sim_server: MuJoCo physics for hbmpc on an LCM bus"};
  std::string scene = "stand";
  std::string clock = "lockstep";
  std::string lcm_url;
  bus::Channels channels;
  sim_server::ServerConfig config;
  bool autostart = false;
  sim_server::ResetRequest reset;
  int64_t seed = 0;
  std::string summary_path;
  std::string plant_json, plant_randomization_json, disturbances_json, sensor_noise_json;
  app.add_option("--scene", scene, "scene name (stand, walk, push) or path to an MJCF file")
      ->capture_default_str();
  app.add_option("--clock", clock, "lockstep | realtime | free")->capture_default_str();
  app.add_option("--plan-every", config.plan_every,
                 "lockstep: physics steps between planning boundaries")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.add_option("--publish-every", config.publish_every, "physics steps between published states")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.add_option("--realtime-rate", config.realtime_rate, "realtime: sim seconds per wall second")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.add_option("--stale-plan-age", config.stale_plan_age_s,
                 "a step under a plan older than this (sim s) counts as a stale-plan step")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  app.add_option("--heartbeat-period", config.heartbeat_period_s, "seconds between heartbeats")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.add_option(
         "--plan-timeout", config.plan_timeout_s,
         "lockstep: seconds to wait for a plan before stepping on the fallback (0: forever)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  app.add_option("--plan-delay-steps", config.plan_delay_steps,
                 "lockstep: physics steps each plan is held back after the state it answers, to "
                 "reproduce a realtime planner's latency deterministically (0: none)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  app.add_flag("--wait-for-episode-status", config.wait_for_episode_status,
               "lockstep: also wait at each boundary for the task manager's acknowledgement");
  app.add_flag("--autostart", autostart,
               "reset (keyframe, --seed, --reset-noise) and start at once");
  app.add_option("--keyframe", reset.keyframe, "autostart keyframe")->capture_default_str();
  app.add_option("--seed", seed, "autostart reset-noise seed")->capture_default_str();
  app.add_option("--reset-noise", reset.noise, "autostart half-width of the qpos noise")
      ->check(CLI::Range(0.0, 1.0))
      ->capture_default_str();
  app.add_option("--max-sim-seconds", config.max_sim_seconds,
                 "exit after this much simulated time (0: run until SIGINT/SIGTERM)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  app.add_option("--summary-json", summary_path, "also write the exit summary to this file");
  app.add_option("--plant", plant_json,
                 "the sim's plant, not the planner's model: JSON of plant/README.md's keys, e.g. "
                 "'{\"friction\": 0.5, \"payload\": {\"body\": \"torso_link\", \"mass\": 5}}'");
  app.add_option("--plant-randomization", plant_randomization_json,
                 "[lo, hi] ranges of plant keys, drawn at each reset from its seed on top of "
                 "--plant, e.g. '{\"friction\": [0.5, 1.0]}'");
  realtime_resources::Flags realtime_flags;
  realtime_resources::AddFlags(&app, &realtime_flags);
  app.add_option("--disturbances", disturbances_json,
                 "pushes and velocity kicks applied to the sim at each episode, seeded by the "
                 "reset's seed: JSON of disturbances/README.md's keys, e.g. '{\"random_pushes\": "
                 "{\"every\": [4, 8], \"impulse\": 20}}'; each one is announced on the "
                 "disturbance channel as it starts");
  app.add_flag("--publish-sensors", config.publish_sensors,
               "publish one robot_sensors_t per physics step on the sensors channel: what the "
               "robot's encoders and IMU measure (sensors/README.md)");
  app.add_option("--sensor-noise", sensor_noise_json,
                 "with --publish-sensors: the sensors' noise, seeded by each reset's seed: off, "
                 "default (the default without this flag) or JSON of sensors/README.md's keys "
                 "overriding the defaults, e.g. '{\"drop_probability\": 0.1}'");
  bus::AddBusFlags(&app, &lcm_url, &channels);
  CLI11_PARSE(app, argc, argv);
  bus::LogToStderr("sim_server");
  model::RouteMuJoCoMessagesToLog();

  try {
    config.clock = sim_server::ParseClock(clock);
    const realtime_resources::Request resources = realtime_resources::ParseFlags(realtime_flags);
    const realtime_resources::Granted granted = realtime_resources::ApplyAndWarn(resources);
    realtime_resources::LogReport("sim_server", resources, granted, /*threads=*/true);
    if (autostart) {
      reset.seed = static_cast<uint64_t>(seed);
      config.autostart = reset;
    }
    sim_server::Simulation simulation(model::LoadModel(model::ResolveScene(scene)));
    // Checked, against the scene, before the bus opens: a bad value starts nothing.
    simulation.SetPlant(
        plant_json.empty() ? plant::PlantSpec{}
                           : plant::PlantSpecFromJson(bus::ParseJsonFlag("--plant", plant_json)),
        plant_randomization_json.empty() ? plant::PlantRandomization{}
                                         : plant::PlantRandomizationFromJson(bus::ParseJsonFlag(
                                               "--plant-randomization", plant_randomization_json)));
    if (!disturbances_json.empty()) {
      simulation.SetDisturbances(disturbances::DisturbanceSpecFromJson(
          bus::ParseJsonFlag("--disturbances", disturbances_json)));
    }
    if (!sensor_noise_json.empty()) {
      if (!config.publish_sensors) {
        throw std::invalid_argument("--sensor-noise needs --publish-sensors");
      }
      // A bare word is a preset; anything else is JSON.
      config.sensor_noise =
          sensors::NoiseSpecFromJson(sensor_noise_json == "off" || sensor_noise_json == "default"
                                         ? nlohmann::json(sensor_noise_json)
                                         : bus::ParseJsonFlag("--sensor-noise", sensor_noise_json));
    }
    bus::Bus bus(lcm_url);
    bus::InstallStopSignals();
    sim_server::SimServer server(config, channels, &bus, &simulation);
    spdlog::info("sim_server: scene '{}', clock {}, bus {}", scene, clock, lcm_url);
    if (simulation.has_plant()) {
      spdlog::info("plant (the sim's only; drawn at each reset): fixed {}, ranges {}",
                   plant::Describe(simulation.fixed_plant()).dump(),
                   plant::Describe(simulation.plant_randomization()).dump());
    }
    if (simulation.has_disturbances()) {
      spdlog::info("disturbances (drawn at each reset from its seed): {}",
                   disturbances::Describe(simulation.disturbance_spec()).dump());
    }
    if (config.publish_sensors) {
      spdlog::info("sensors: published on {} every physics step, noise {}", channels.sensors,
                   sensors::Describe(config.sensor_noise).dump());
    }
    const int code = server.Run();
    const std::string summary = sim_server::SummaryToJson(server.Summary()).dump();
    std::cout << summary << std::endl;
    if (!summary_path.empty()) std::ofstream(summary_path) << summary << "\n";
    return code;
  } catch (const std::exception& e) {
    spdlog::error("sim_server: {}", e.what());
    return 2;
  }
}
