#include "sensors/noise.h"

#include <mujoco/mujoco.h>

#include <cmath>
#include <sstream>

namespace hbmpc::sensors {
namespace {

using nlohmann::json;

std::string Number(double v) {
  std::ostringstream out;
  out << v;
  return out.str();
}

// "sensor_noise.NAME: " built by append: GCC 12 warns (-Wrestrict, a false positive) on
// "literal" + std::string chains here.
std::string Prefix(const std::string& name) {
  std::string key = "sensor_noise.";
  key.append(name).append(": ");
  return key;
}

std::string AllowedKeys() {
  std::string list;
  for (const NoiseKey& k : NoiseKeys()) list += (list.empty() ? "" : ", ") + std::string(k.name);
  return list;
}

// q <- q * exp(v / 2): a rotation by the rotation vector v (rad) in q's own frame.
void RotateLocal(double q[4], const double v[3]) {
  const double angle = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
  if (angle == 0) return;
  const double axis[3] = {v[0] / angle, v[1] / angle, v[2] / angle};
  double dq[4], out[4];
  mju_axisAngle2Quat(dq, axis, angle);
  mju_mulQuat(out, q, dq);
  for (int k = 0; k < 4; ++k) q[k] = out[k];
}

// q <- Rz(angle) * q: a rotation about world z.
void RotateWorldZ(double q[4], double angle) {
  if (angle == 0) return;
  const double z[3] = {0, 0, 1};
  double dq[4], out[4];
  mju_axisAngle2Quat(dq, z, angle);
  mju_mulQuat(out, dq, q);
  for (int k = 0; k < 4; ++k) q[k] = out[k];
}

}  // namespace

NoiseSpec NoiseSpec::Off() {
  NoiseSpec s;
  for (const NoiseKey& k : NoiseKeys()) s.*k.field = 0;
  return s;
}

bool NoiseSpec::ExactReadings() const {
  for (const NoiseKey& k : NoiseKeys()) {
    if (std::string(k.name) != "drop_probability" && this->*k.field != 0) return false;
  }
  return true;
}

const std::vector<NoiseKey>& NoiseKeys() {
  static const std::vector<NoiseKey> keys = {
      {"gyro_noise_density", &NoiseSpec::gyro_noise_density, 0, 0.1, "rad/s/sqrt(Hz)"},
      {"gyro_bias_sigma", &NoiseSpec::gyro_bias_sigma, 0, 1, "rad/s"},
      {"gyro_bias_walk", &NoiseSpec::gyro_bias_walk, 0, 0.1, "rad/s/sqrt(s)"},
      {"accel_noise_density", &NoiseSpec::accel_noise_density, 0, 1, "m/s^2/sqrt(Hz)"},
      {"accel_bias_sigma", &NoiseSpec::accel_bias_sigma, 0, 5, "m/s^2"},
      {"accel_bias_walk", &NoiseSpec::accel_bias_walk, 0, 1, "m/s^2/sqrt(s)"},
      {"encoder_resolution", &NoiseSpec::encoder_resolution, 0, 0.1, "rad (0: not quantised)"},
      {"encoder_velocity_noise", &NoiseSpec::encoder_velocity_noise, 0, 10, "rad/s"},
      {"orientation_tilt_noise", &NoiseSpec::orientation_tilt_noise, 0, 0.5, "rad"},
      {"orientation_yaw_drift", &NoiseSpec::orientation_yaw_drift, 0, 0.1, "rad/s"},
      {"drop_probability", &NoiseSpec::drop_probability, 0, 0.99, "per message"},
  };
  return keys;
}

json Describe(const NoiseSpec& spec) {
  json j = json::object();
  for (const NoiseKey& k : NoiseKeys()) j[k.name] = spec.*k.field;
  return j;
}

NoiseSpec NoiseSpecFromJson(const json& j, const NoiseSpec& base) {
  if (j.is_string() && j.get<std::string>() == "off") return NoiseSpec::Off();
  if (j.is_string() && j.get<std::string>() == "default") return NoiseSpec{};
  if (!j.is_object()) {
    throw NoiseError(
        "sensor_noise: expected off, default or a map of keys overriding the "
        "defaults (" +
        AllowedKeys() + "), got " + j.dump());
  }
  NoiseSpec spec = base;
  for (const auto& [name, value] : j.items()) {
    const NoiseKey* key = nullptr;
    for (const NoiseKey& k : NoiseKeys()) {
      if (name == k.name) key = &k;
    }
    if (key == nullptr) {
      throw NoiseError(Prefix(name) + "unknown key; allowed: " + AllowedKeys());
    }
    std::string range = "[";
    range.append(Number(key->lo))
        .append(", ")
        .append(Number(key->hi))
        .append("] ")
        .append(key->unit);
    if (!value.is_number()) {
      throw NoiseError(Prefix(name) + "expected a number in " + range + ", got " + value.dump());
    }
    const double v = value.get<double>();
    if (!std::isfinite(v) || v < key->lo || v > key->hi) {
      throw NoiseError(Prefix(name) + Number(v) + " is outside " + range);
    }
    spec.*key->field = v;
  }
  return spec;
}

NoiseModel::NoiseModel(const NoiseSpec& spec, double timestep) : spec_(spec), timestep_(timestep) {
  if (!(timestep > 0)) throw NoiseError("sensor_noise: the physics timestep must be > 0");
  Reset(0);
}

void NoiseModel::Reset(uint64_t seed) {
  const uint64_t base = random::DeriveSeed(seed, kSensorNoiseStream);
  bias_rng_ = random::Rng(random::DeriveSeed(base, 0));
  step_rng_ = random::Rng(random::DeriveSeed(base, 1));
  drop_rng_ = random::Rng(random::DeriveSeed(base, 2));
  for (double& b : gyro_bias_) b = spec_.gyro_bias_sigma * bias_rng_.Normal();
  for (double& b : accel_bias_) b = spec_.accel_bias_sigma * bias_rng_.Normal();
  yaw_rate_ = spec_.orientation_yaw_drift * bias_rng_.Normal();
  yaw_error_ = 0;
}

void NoiseModel::Corrupt(bool stepped, hbmpc_msgs::robot_sensors_t* msg) {
  if (spec_.ExactReadings()) {
    msg->noise = hbmpc_msgs::robot_sensors_t::NOISE_OFF;
    return;
  }
  msg->noise = hbmpc_msgs::robot_sensors_t::NOISE_MODEL;
  // A white-noise density n (unit/sqrt(Hz)) sampled every h seconds is a sequence of independent
  // draws of sigma n / sqrt(h); a random walk of density w moves by w sqrt(h) per sample.
  const double per_sample = 1.0 / std::sqrt(timestep_);
  const double per_step = std::sqrt(timestep_);
  if (stepped) {
    for (double& b : gyro_bias_) b += spec_.gyro_bias_walk * per_step * step_rng_.Normal();
    for (double& b : accel_bias_) b += spec_.accel_bias_walk * per_step * step_rng_.Normal();
    yaw_error_ += yaw_rate_ * timestep_;
  }
  for (int k = 0; k < 3; ++k) {
    msg->gyro[k] += gyro_bias_[static_cast<size_t>(k)] +
                    spec_.gyro_noise_density * per_sample * step_rng_.Normal();
  }
  for (int k = 0; k < 3; ++k) {
    msg->accelerometer[k] += accel_bias_[static_cast<size_t>(k)] +
                             spec_.accel_noise_density * per_sample * step_rng_.Normal();
  }
  const double q = spec_.encoder_resolution;
  for (double& p : msg->joint_pos) {
    if (q > 0) p = q * std::round(p / q);
  }
  for (double& v : msg->joint_vel) v += spec_.encoder_velocity_noise * step_rng_.Normal();
  if (msg->has_orientation) {
    const double tilt[3] = {spec_.orientation_tilt_noise * step_rng_.Normal(),
                            spec_.orientation_tilt_noise * step_rng_.Normal(), 0};
    RotateLocal(msg->orientation, tilt);
    RotateWorldZ(msg->orientation, yaw_error_);
    mju_normalize4(msg->orientation);
  }
}

bool NoiseModel::Drop() {
  return spec_.drop_probability > 0 && drop_rng_.Uniform() < spec_.drop_probability;
}

}  // namespace hbmpc::sensors
