// Research probe (issue 20): the state estimator on a recorded episode's true states. Reads the
// robot_state_t stream of an `hbmpc run` log (publish_every 1: a state every physics step),
// rebuilds exact sensor readings from it (the IMU from mj_forward at each state under the next
// state's controls, the encoders of the state after), runs the estimator and prints its errors
// against the recorded truth and its contact detection against MuJoCo's contacts, as JSON.
//
//   build/bin/hbmpc run scenarios/walk.yaml --set publish_every=1 --out out/walk
//   build/bin/estimator_probe out/walk/run.lcmlog --scene walk

#include <CLI/CLI.hpp>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <lcm/lcm-cpp.hpp>
#include <nlohmann/json.hpp>
#include <vector>

#include "hbmpc_msgs/robot_state_t.hpp"
#include "model/model.h"
#include "state_estimator/estimator.h"
#include "tests/state_estimator/mujoco_sensors.h"

namespace {

using namespace hbmpc;
using namespace hbmpc::state_estimator;
using Vec3 = Eigen::Vector3d;

struct Series {
  double sum2 = 0, max = 0;
  int n = 0;
  void Add(double e) {
    sum2 += e * e;
    max = std::max(max, std::abs(e));
    ++n;
  }
  nlohmann::json Json(double scale = 1) const {
    return {{"rms", scale * std::sqrt(sum2 / std::max(1, n))}, {"max", scale * max}};
  }
};

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"estimator_probe: the state estimator on a recorded episode's true states"};
  std::string log_path, scene = "walk", channel = "HBMPC_STATE";
  double skip_s = 0.5;
  EstimatorConfig config;
  int trace = 0;
  bool gyro_after = false;
  app.add_flag("--gyro-after-step", gyro_after,
               "the gyro of the state the encoders are of (default: of the step's start, as "
               "mjData.sensordata after mj_step)");
  bool pin_bias = false, no_floor = false, pin_gyro = false, pin_accel = false;
  app.add_flag("--pin-gyro-bias", pin_gyro, "no gyro bias state");
  app.add_flag("--pin-accel-bias", pin_accel, "no accelerometer bias state");
  app.add_flag("--pin-bias", pin_bias, "no bias states (zero, certain)");
  app.add_flag("--no-floor", no_floor, "no floor measurements");
  std::string detector = "still", odometry = "position";
  app.add_option("--odometry", odometry, "leg odometry: velocity | position")
      ->check(CLI::IsMember({"velocity", "position"}))
      ->capture_default_str();
  app.add_option("--still-velocity", config.noise.still_velocity, "m/s")->capture_default_str();
  app.add_option("--gyro-bias-z", config.noise.initial_gyro_bias_z, "rad/s, initial sigma")
      ->capture_default_str();
  app.add_option("--gyro-bias-walk-z", config.noise.gyro_bias_walk_z, "rad/s^2/sqrt(Hz)")
      ->capture_default_str();
  app.add_option("--flat-tolerance", config.flat_tolerance, "m")->capture_default_str();
  app.add_option("--foot-gate", config.noise.foot_gate, "chi-square")->capture_default_str();
  app.add_option("--still-on", config.contact.still_on, "m/s")->capture_default_str();
  app.add_option("--still-off", config.contact.still_off, "m/s")->capture_default_str();
  app.add_option("--detector", detector, "contact detector: still | load | kinematic")
      ->check(CLI::IsMember({"still", "load", "kinematic"}))
      ->capture_default_str();
  app.add_option("--trace", trace, "print truth and estimate every N steps to stderr (0: off)");
  app.add_option("log", log_path, "an hbmpc run log with a state every physics step")->required();
  app.add_option("--scene", scene, "the scene the run used")->capture_default_str();
  app.add_option("--channel", channel, "the true state channel")->capture_default_str();
  app.add_option("--skip", skip_s, "seconds at the start left out of the statistics")
      ->capture_default_str();
  app.add_option("--contact-on", config.contact.on, "m")->capture_default_str();
  app.add_option("--contact-off", config.contact.off, "m")->capture_default_str();
  app.add_option("--kinematics-noise", config.noise.kinematics, "m")->capture_default_str();
  CLI11_PARSE(app, argc, argv);

  config.contact.detector = detector == "load"        ? ContactConfig::Detector::kLoad
                            : detector == "kinematic" ? ContactConfig::Detector::kKinematic
                                                      : ContactConfig::Detector::kStill;
  config.odometry = odometry == "position" ? EstimatorConfig::Odometry::kPosition
                                           : EstimatorConfig::Odometry::kVelocity;
  if (pin_bias) {
    config.noise.initial_gyro_bias = config.noise.gyro_bias_walk = 0;
    config.noise.initial_accel_bias = config.noise.accel_bias_walk = 0;
  }
  if (pin_gyro) {
    config.noise.initial_gyro_bias = config.noise.gyro_bias_walk = 0;
    config.noise.initial_gyro_bias_z = config.noise.gyro_bias_walk_z = 0;
  }
  if (pin_accel) config.noise.initial_accel_bias = config.noise.accel_bias_walk = 0;
  config.use_floor = !no_floor;
  const model::ModelPtr m = model::LoadModel(model::ResolveScene(scene));
  lcm::LogFile log(log_path, "r");
  if (!log.good()) {
    std::cerr << "estimator_probe: cannot read " << log_path << "\n";
    return 2;
  }
  std::vector<hbmpc_msgs::robot_state_t> states;
  for (const lcm::LogEvent* e = log.readNextEvent(); e; e = log.readNextEvent()) {
    if (e->channel != channel) continue;
    hbmpc_msgs::robot_state_t s;
    if (s.decode(e->data, 0, e->datalen) < 0 || s.nq != m->nq) continue;
    // The last episode, steps in order (the states before a reset belong to another).
    if (!states.empty() && s.episode_id != states.back().episode_id) states.clear();
    if (!states.empty() && s.physics_step != states.back().physics_step + 1) {
      if (s.physics_step <= states.back().physics_step) continue;  // duplicates
      std::cerr << "estimator_probe: physics_step jumps from " << states.back().physics_step
                << " to " << s.physics_step << "; the log needs publish_every 1\n";
      return 2;
    }
    states.push_back(std::move(s));
  }
  if (states.size() < 3) {
    std::cerr << "estimator_probe: fewer than 3 consecutive states on " << channel << "\n";
    return 2;
  }

  Estimator estimator(m.get(), config);
  const RobotLayout& l = estimator.layout();
  model::DataPtr d = model::MakeData(m.get());
  const int floor = mj_name2id(m.get(), mjOBJ_GEOM, "floor");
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
  Series height, position, orientation, tilt, yaw, velocity, angular_velocity, joint_velocity;
  // Step-to-step change of the velocity error: the jitter a planner's feedback gains amplify.
  Series velocity_jitter;
  Vec3 last_velocity_error = Vec3::Zero();
  bool have_last = false;
  std::array<std::array<int, 4>, 2> confusion{};  // per foot: [truth*2 + estimate]
  for (size_t k = 0; k + 1 < states.size(); ++k) {
    // State k under the controls of the step k -> k+1 (state k+1's ctrl): the IMU of that step.
    load(states[k], states[k + 1].ctrl);
    SensorReading r = testing::Now(m.get(), d.get(), l);
    std::array<bool, 2> truth_contact{};
    for (int f = 0; f < 2; ++f)
      truth_contact[f] = testing::SoleOnFloor(m.get(), d.get(), l.sole_geoms[f], floor);
    if (k == 0) {
      r.has_orientation = true;
      estimator.Initialize(r, BaseGuess{states[0].qpos[0], states[0].qpos[1], 0.0});
    }
    load(states[k + 1], states[k + 1].ctrl);
    testing::ReadEncoders(m.get(), d.get(), l, &r);
    if (gyro_after) r.gyro = testing::Now(m.get(), d.get(), l).gyro;
    std::array<double, 2> true_speed{};
    if (trace > 0) {
      mj_forward(m.get(), d.get());
      for (int f = 0; f < 2; ++f) {
        double v6[6];
        mj_objectVelocity(m.get(), d.get(), mjOBJ_SITE, l.foot_sites[f], v6, 0);
        true_speed[f] = Vec3(v6[3], v6[4], v6[5]).norm();
      }
    }
    estimator.Update(r, m->opt.timestep);
    const hbmpc_msgs::robot_state_t& t = states[k + 1];
    const Estimate& e = estimator.estimate();
    if (trace > 0 && k % trace == 0) {
      const Eigen::Vector3d te = Eigen::Quaterniond(t.qpos[3], t.qpos[4], t.qpos[5], t.qpos[6])
                                     .toRotationMatrix()
                                     .eulerAngles(2, 1, 0);
      const Eigen::Vector3d ee = Eigen::Quaterniond(e.qpos[3], e.qpos[4], e.qpos[5], e.qpos[6])
                                     .toRotationMatrix()
                                     .eulerAngles(2, 1, 0);
      std::fprintf(stderr,
                   "t %.3f ypr %.3f %.3f %.3f est %.3f %.3f %.3f | z %.3f est %.3f | v %.2f %.2f "
                   "%.2f est %.2f %.2f %.2f | contact %d%d est %d%d load %.2f %.2f speed %.2f %.2f "
                   "true %.2f %.2f | bg %.3f %.3f %.3f ba %.2f "
                   "%.2f %.2f\n",
                   t.time, te[0], te[1], te[2], ee[0], ee[1], ee[2], t.qpos[2], e.qpos[2],
                   t.qvel[0], t.qvel[1], t.qvel[2], e.qvel[0], e.qvel[1], e.qvel[2],
                   truth_contact[0], truth_contact[1], e.contact[0], e.contact[1], e.load[0],
                   e.load[1], e.foot_speed[0], e.foot_speed[1], true_speed[0], true_speed[1],
                   estimator.filter().gyro_bias().x(), estimator.filter().gyro_bias().y(),
                   estimator.filter().gyro_bias().z(), estimator.filter().accel_bias().x(),
                   estimator.filter().accel_bias().y(), estimator.filter().accel_bias().z());
    }
    if (t.time < skip_s) continue;
    height.Add(e.qpos[2] - t.qpos[2]);
    position.Add(
        (Vec3(e.qpos[0], e.qpos[1], e.qpos[2]) - Vec3(t.qpos[0], t.qpos[1], t.qpos[2])).norm());
    const Eigen::Quaterniond q(t.qpos[3], t.qpos[4], t.qpos[5], t.qpos[6]);
    const Eigen::Quaterniond qe(e.qpos[3], e.qpos[4], e.qpos[5], e.qpos[6]);
    orientation.Add(q.angularDistance(qe));
    const Eigen::Matrix3d rt = q.toRotationMatrix(), re = qe.toRotationMatrix();
    tilt.Add(std::acos(std::clamp(rt.col(2).dot(re.col(2)), -1.0, 1.0)));
    yaw.Add(
        std::remainder(std::atan2(re(1, 0), re(0, 0)) - std::atan2(rt(1, 0), rt(0, 0)), 2 * M_PI));
    for (int i = 6; i < m->nv; ++i) joint_velocity.Add(e.qvel[i] - t.qvel[i]);
    const Vec3 velocity_error =
        Vec3(e.qvel[0], e.qvel[1], e.qvel[2]) - Vec3(t.qvel[0], t.qvel[1], t.qvel[2]);
    velocity.Add(velocity_error.norm());
    if (have_last) velocity_jitter.Add((velocity_error - last_velocity_error).norm());
    last_velocity_error = velocity_error;
    have_last = true;
    angular_velocity.Add(
        (Vec3(e.qvel[3], e.qvel[4], e.qvel[5]) - Vec3(t.qvel[3], t.qvel[4], t.qvel[5])).norm());
    // Truth is the contacts at state k (the step's start), one step before the estimate's.
    for (int f = 0; f < 2; ++f) ++confusion[f][2 * truth_contact[f] + e.contact[f]];
  }
  nlohmann::json contacts;
  int agree = 0, total = 0;
  for (int f = 0; f < 2; ++f) {
    contacts[f == 0 ? "left" : "right"] = {{"true_contact_detected", confusion[f][3]},
                                           {"true_contact_missed", confusion[f][2]},
                                           {"no_contact_detected_as_contact", confusion[f][1]},
                                           {"no_contact_detected", confusion[f][0]}};
    agree += confusion[f][0] + confusion[f][3];
    for (int c : confusion[f]) total += c;
  }
  contacts["agreement"] = static_cast<double>(agree) / std::max(1, total);
  const nlohmann::json report = {{"log", log_path},
                                 {"steps", height.n},
                                 {"base_height_m", height.Json()},
                                 {"base_position_m", position.Json()},
                                 {"orientation_deg", orientation.Json(180 / M_PI)},
                                 {"tilt_deg", tilt.Json(180 / M_PI)},
                                 {"yaw_deg", yaw.Json(180 / M_PI)},
                                 {"joint_velocity_rad_s", joint_velocity.Json()},
                                 {"base_linear_velocity_m_s", velocity.Json()},
                                 {"base_linear_velocity_jitter_m_s", velocity_jitter.Json()},
                                 {"base_angular_velocity_rad_s", angular_velocity.Json()},
                                 {"contacts", contacts}};
  std::cout << report.dump(2) << std::endl;
  return 0;
}
