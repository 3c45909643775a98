// Research tool (issue 20), until sim_server publishes robot_sensors_t itself: turns the sim's
// true states into the sensors message an exact (noise-off) robot would send, so that the state
// estimator and a planner on its estimate can run in the loop today. Needs the sim to publish a
// state every physics step (--publish-every 1). The IMU of state k is read at state k-1 under
// state k's controls (the step k-1 -> k, as mjData.sensordata after mj_step), or, with
// --gyro-after-step, the gyro at state k; the encoders are state k's.
//
//   sim_server ... --publish-every 1 &
//   sensors_from_truth --scene walk &
//   state_estimator --scene walk &
//   mpc_server ... --state-channel HBMPC_STATE_ESTIMATE &

#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <optional>

#include "bus/bus.h"
#include "bus/channels.h"
#include "bus/clock.h"
#include "bus/logging.h"
#include "bus/stop_signal.h"
#include "hbmpc_msgs/robot_state_t.hpp"
#include "model/model.h"
#include "model/mujoco_log.h"
#include "state/state_check.h"
#include "tests/state_estimator/mujoco_sensors.h"

int main(int argc, char** argv) {
  using namespace hbmpc;
  using namespace hbmpc::state_estimator;
  CLI::App app{"sensors_from_truth: exact robot_sensors_t from the sim's true states"};
  std::string scene = "walk", lcm_url;
  bool gyro_after = false;
  bus::Channels channels;
  app.add_option("--scene", scene, "the sim's scene")->capture_default_str();
  app.add_flag("--gyro-after-step", gyro_after, "the gyro of the state the encoders are of");
  bus::AddBusFlags(&app, &lcm_url, &channels);
  CLI11_PARSE(app, argc, argv);
  bus::LogToStderr("sensors_from_truth");
  model::RouteMuJoCoMessagesToLog();
  try {
    const model::ModelPtr m = model::LoadModel(model::ResolveScene(scene));
    const int64_t fingerprint = model::InterfaceFingerprint(m.get());
    const RobotLayout l = MakeRobotLayout(m.get());
    model::DataPtr d = model::MakeData(m.get());
    bus::Bus bus(lcm_url);
    bus::InstallStopSignals();
    std::optional<hbmpc_msgs::robot_state_t> previous;
    const auto load = [&](const hbmpc_msgs::robot_state_t& s, const std::vector<double>& ctrl) {
      mju_copy(d->qpos, s.qpos.data(), m->nq);
      mju_copy(d->qvel, s.qvel.data(), m->nv);
      mju_copy(d->ctrl, ctrl.data(), m->nu);
      for (int i = 0; i < m->nmocap; ++i) {
        mju_copy(d->mocap_pos + 3 * i, s.mocap_pos[i].data(), 3);
        mju_copy(d->mocap_quat + 4 * i, s.mocap_quat[i].data(), 4);
      }
      d->time = s.time;
    };
    bus.Subscribe<hbmpc_msgs::robot_state_t>(
        channels.state, "state",
        [&](const hbmpc_msgs::robot_state_t& s) {
          if (!state::CheckState(s, m.get(), fingerprint).ok()) return;
          const bool consecutive = previous && previous->episode_id == s.episode_id &&
                                   previous->physics_step + 1 == s.physics_step;
          // The step that led here started at the previous state under this state's controls.
          load(consecutive ? *previous : s, s.ctrl);
          SensorReading r = testing::Now(m.get(), d.get(), l);
          load(s, s.ctrl);
          testing::ReadEncoders(m.get(), d.get(), l, &r);
          // The IMU's own orientation estimate is of state k (exact, as the noise-off sim's).
          const SensorReading now = testing::Now(m.get(), d.get(), l);
          r.orientation = now.orientation;
          if (gyro_after) r.gyro = now.gyro;
          hbmpc_msgs::robot_sensors_t msg = testing::ToMessage(
              m.get(), d.get(), l, r, s.episode_id, s.physics_step, s.seq, s.awaiting_plan);
          msg.utime = s.utime;
          msg.publish_wall_utime = bus::WallMicros();
          bus.Publish(channels.sensors, &msg);
          previous = s;
        },
        /*queue_capacity=*/1000);
    spdlog::info("sensors_from_truth: {} -> {} (scene '{}')", channels.state, channels.sensors,
                 scene);
    while (!bus::StopRequested()) bus.HandleFor(0.05);
    return 0;
  } catch (const std::exception& e) {
    spdlog::error("sensors_from_truth: {}", e.what());
    return 2;
  }
}
