#pragma once
// The seeded noise of sim_server's sensors: white noise, a constant bias drawn per episode and a
// bias random walk on the gyro and the accelerometer, the IMU filter's orientation (roll and pitch
// with white noise, yaw drifting at a rate drawn per episode), encoder quantisation, white noise
// on encoder velocity, and dropped messages. Every draw comes from the episode's seed through
// random/ (as the plant's), in a fixed order, so that lockstep runs repeat bit for bit.
// README.md in this folder gives the default values with their arithmetic.

#include <array>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>
#include <vector>

#include "hbmpc_msgs/robot_sensors_t.hpp"
#include "random/rng.h"

namespace hbmpc::sensors {

// Thrown for a bad value; what() starts with the key ("sensor_noise.drop_probability: ...").
class NoiseError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

// The defaults are a Bosch BMI088 IMU (after a start-up calibration) and 14-bit joint encoders;
// README.md has the arithmetic.
struct NoiseSpec {
  double gyro_noise_density = 2.4434609527920614e-4;      // rad/s/sqrt(Hz): 0.014 deg/s/sqrt(Hz)
  double gyro_bias_sigma = 1.7453292519943296e-3;         // rad/s, per axis, per episode: 0.1 deg/s
  double gyro_bias_walk = 4e-5;                           // rad/s/sqrt(s)
  double accel_noise_density = 1.7161637500000001e-3;     // m/s^2/sqrt(Hz): 175 ug/sqrt(Hz)
  double accel_bias_sigma = 0.04903325;                   // m/s^2, per axis, per episode: 5 mg
  double accel_bias_walk = 4e-4;                          // m/s^2/sqrt(s)
  double encoder_resolution = 3.8349519697141029e-4;      // rad: 2 pi / 2^14 (0: not quantised)
  double encoder_velocity_noise = 0.05;                   // rad/s
  double orientation_tilt_noise = 3.4906585039886592e-3;  // rad, roll and pitch: 0.2 deg
  double orientation_yaw_drift = 1.7453292519943296e-3;   // rad/s, per episode: 0.1 deg/s
  double drop_probability = 0.001;                        // per message

  // `sensor_noise: off`: exact readings, no message dropped.
  static NoiseSpec Off();
  // No noise on any reading (messages may still be dropped).
  bool ExactReadings() const;
  bool operator==(const NoiseSpec&) const = default;
};

// Every key with its value.
nlohmann::json Describe(const NoiseSpec& spec);

// "off" | "default" | an object of keys that override `base` (the defaults unless given). Throws
// NoiseError naming the key and the allowed range for an unknown key, a wrong type or a value out
// of range.
NoiseSpec NoiseSpecFromJson(const nlohmann::json& j, const NoiseSpec& base = NoiseSpec{});

// The keys, in Describe's order, with their allowed range and unit (for messages and docs).
struct NoiseKey {
  const char* name;
  double NoiseSpec::*field;
  double lo, hi;
  const char* unit;
};
const std::vector<NoiseKey>& NoiseKeys();

// One episode of noise on one model's readings.
class NoiseModel {
 public:
  // timestep: the physics step (s), the sensors' sample period.
  NoiseModel(const NoiseSpec& spec, double timestep);

  const NoiseSpec& spec() const { return spec_; }

  // A new episode: its biases and yaw drift rate drawn from the seed; streams restart.
  void Reset(uint64_t seed);

  // Adds this reading's noise to an exact reading in place and sets msg->noise. `stepped` as
  // SensorReader::Read: the biases walk and the yaw drifts by one physics step first. Draws the
  // same count of numbers whatever the values are.
  void Corrupt(bool stepped, hbmpc_msgs::robot_sensors_t* msg);

  // Whether the next message is dropped (one draw per message offered, from a stream of its own).
  bool Drop();

  const std::array<double, 3>& gyro_bias() const { return gyro_bias_; }
  const std::array<double, 3>& accel_bias() const { return accel_bias_; }
  double yaw_error() const { return yaw_error_; }

  // The stream the noise draws from: random::DeriveSeed(seed, kSensorNoiseStream).
  static constexpr uint64_t kSensorNoiseStream = 0x73656e736f7273ull;  // "sensors"

 private:
  NoiseSpec spec_;
  double timestep_;
  random::Rng bias_rng_{0};
  random::Rng step_rng_{0};
  random::Rng drop_rng_{0};
  std::array<double, 3> gyro_bias_ = {0, 0, 0};
  std::array<double, 3> accel_bias_ = {0, 0, 0};
  double yaw_rate_ = 0;
  double yaw_error_ = 0;
};

}  // namespace hbmpc::sensors
