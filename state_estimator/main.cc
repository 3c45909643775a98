// state_estimator: the robot's state from what its sensors measure. Subscribes to robot_sensors_t
// (sim_server's, or a robot driver's), runs the floating-base filter (state_estimator/README.md)
// and publishes the estimate as robot_state_t for the planner, on its own channel.

#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <cstdio>

#include "bus/bus.h"
#include "bus/channels.h"
#include "bus/clock.h"
#include "bus/heartbeat.h"
#include "bus/logging.h"
#include "bus/rate_limited_log.h"
#include "bus/stop_signal.h"
#include "model/model.h"
#include "model/mujoco_log.h"
#include "state_estimator/estimator_node.h"

int main(int argc, char** argv) {
  using namespace hbmpc;
  CLI::App app{"state_estimator: the robot's state from its sensors, for hbmpc on an LCM bus"};
  std::string scene = "stand";
  std::string lcm_url;
  bus::Channels channels;
  // The estimate is not the sim's state: its own channel, so that truth stays for scoring.
  channels.state = "HBMPC_STATE_ESTIMATE";
  state_estimator::NodeConfig config;
  double heartbeat_period_s = 0.5;
  app.add_option("--scene", scene, "scene name (stand, walk, push) or path to an MJCF file")
      ->capture_default_str();
  app.add_option("--max-gap-steps", config.max_gap_steps,
                 "a hole in physics_step longer than this starts the filter over")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.add_option("--keyframe", config.keyframe,
                 "keyframe whose pelvis x, y and yaw start each episode")
      ->capture_default_str();
  app.add_option("--heartbeat-period", heartbeat_period_s, "seconds between heartbeats")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  bus::AddBusFlags(&app, &lcm_url, &channels);
  CLI11_PARSE(app, argc, argv);
  bus::LogToStderr("state_estimator");
  model::RouteMuJoCoMessagesToLog();

  try {
    model::ModelPtr model = model::LoadModel(model::ResolveScene(scene));
    bus::Bus bus(lcm_url);
    bus::InstallStopSignals();
    state_estimator::EstimatorNode node(model.get(), config, &bus.counters());
    bus::Heartbeat heartbeat(&bus, channels.heartbeat, "state_estimator", heartbeat_period_s,
                             node.fingerprint());
    bus::RateLimitedLog log;
    bus.Subscribe<hbmpc_msgs::robot_sensors_t>(
        channels.sensors, "sensors",
        [&](const hbmpc_msgs::robot_sensors_t& msg) {
          const int64_t reinits = bus.counters().Get("estimator_reinitialised");
          hbmpc_msgs::robot_state_t* state = node.Process(msg);
          if (bus.counters().Get("estimator_reinitialised") != reinits) {
            spdlog::info("state_estimator: filter started over ({}) at episode {} step {}",
                         node.last_reinit_reason(), msg.episode_id, msg.physics_step);
          }
          if (!state) {
            const std::string& why = node.last_rejection();
            if (!why.empty() && !node.last_rejection_detail().empty()) {
              log.Warn(why, "state_estimator: rejected a sensors message (" + why +
                                "): " + node.last_rejection_detail());
            }
            return;
          }
          state->publish_wall_utime = bus::WallMicros();
          // seq is the sim's state seq (the plan answers it): sent as it is.
          bus.Resend(channels.state, *state);
        },
        /*queue_capacity=*/100, bus::Bus::Publishers::kOne);
    spdlog::info("state_estimator: scene '{}', sensors on {}, estimates on {}, bus {}", scene,
                 channels.sensors, channels.state, lcm_url);
    using hbmpc_msgs::heartbeat_t;
    heartbeat.Publish(heartbeat_t::READY, "waiting for sensors");
    while (!bus::StopRequested()) {
      bus.HandleFor(0.05);
      if (!node.initialized()) {
        heartbeat.Tick(heartbeat_t::READY, "waiting for sensors");
      } else {
        const state_estimator::Estimate& e = node.estimator().estimate();
        char detail[160];
        std::snprintf(detail, sizeof(detail),
                      "sigma position %.4f m, orientation %.4f rad, velocity %.4f m/s; feet %d%d",
                      e.position_sigma, e.orientation_sigma, e.velocity_sigma, e.contact[0],
                      e.contact[1]);
        heartbeat.Tick(heartbeat_t::RUNNING, detail);
      }
    }
    heartbeat.Publish(heartbeat_t::STOPPING, "exiting");
    return 0;
  } catch (const std::exception& e) {
    spdlog::error("state_estimator: {}", e.what());
    return 2;
  }
}
