// sensors/noise.h: each noise term alone against its hand-worked statistics, the defaults'
// arithmetic, seeding, the JSON form with its errors; and state/sensors_check.h on the readings of
// the Push scene.

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "model/fingerprint.h"
#include "model/model.h"
#include "sensors/noise.h"
#include "sensors/sensors.h"
#include "state/sensors_check.h"

namespace hbmpc::sensors {
namespace {

using hbmpc_msgs::robot_sensors_t;
constexpr double kH = 0.002;

robot_sensors_t ZeroReading(int joints = 2) {
  robot_sensors_t m{};
  m.num_joints = joints;
  m.joint_pos.assign(static_cast<size_t>(joints), 0.0);
  m.joint_vel.assign(static_cast<size_t>(joints), 0.0);
  m.has_orientation = 1;
  m.orientation[0] = 1;
  return m;
}

// Only the named key of the defaults, every other one off.
NoiseSpec Only(const std::string& name, double value) {
  NoiseSpec s = NoiseSpec::Off();
  for (const NoiseKey& k : NoiseKeys()) {
    if (name == k.name) s.*k.field = value;
  }
  return s;
}

struct Stats {
  double mean = 0, sd = 0;
};
Stats Of(const std::vector<double>& x) {
  Stats s;
  for (double v : x) s.mean += v;
  s.mean /= static_cast<double>(x.size());
  for (double v : x) s.sd += (v - s.mean) * (v - s.mean);
  s.sd = std::sqrt(s.sd / static_cast<double>(x.size() - 1));
  return s;
}

TEST(NoiseSpec, TheDefaultsAreTheDatasheetArithmetic) {
  const NoiseSpec d;
  // BMI088 gyro 0.014 deg/s/sqrt(Hz); per 500 Hz sample sigma = density * sqrt(500) = 0.313 deg/s.
  EXPECT_DOUBLE_EQ(d.gyro_noise_density, 0.014 * std::numbers::pi / 180);
  EXPECT_NEAR(d.gyro_noise_density / std::sqrt(kH), 5.4638e-3, 1e-6);
  // 175 ug/sqrt(Hz) at g = 9.80665: per sample 0.0384 m/s^2.
  EXPECT_DOUBLE_EQ(d.accel_noise_density, 175e-6 * 9.80665);
  EXPECT_NEAR(d.accel_noise_density / std::sqrt(kH), 0.038376, 1e-5);
  EXPECT_DOUBLE_EQ(d.encoder_resolution, 2 * std::numbers::pi / 16384);
  EXPECT_FALSE(d.ExactReadings());
  EXPECT_TRUE(NoiseSpec::Off().ExactReadings());
  EXPECT_TRUE(Only("drop_probability", 0.5).ExactReadings()) << "drops do not change readings";
}

TEST(NoiseModel, OffLeavesTheReadingBitForBitAndDropsNothing) {
  NoiseModel noise(NoiseSpec::Off(), kH);
  noise.Reset(7);
  robot_sensors_t m = ZeroReading();
  m.gyro[0] = 0.1234567;
  m.joint_pos[1] = 0.0123456789;
  noise.Corrupt(true, &m);
  EXPECT_EQ(m.gyro[0], 0.1234567);
  EXPECT_EQ(m.joint_pos[1], 0.0123456789);
  EXPECT_EQ(m.noise, int8_t{robot_sensors_t::NOISE_OFF});
  for (int i = 0; i < 1000; ++i) EXPECT_FALSE(noise.Drop());
}

TEST(NoiseModel, WhiteGyroNoiseHasTheDensityTimesSqrtRate) {
  NoiseModel noise(Only("gyro_noise_density", 2.4434609527920614e-4), kH);
  noise.Reset(1);
  std::vector<double> x;
  for (int i = 0; i < 20000; ++i) {
    robot_sensors_t m = ZeroReading();
    noise.Corrupt(true, &m);
    x.push_back(m.gyro[2]);
    EXPECT_EQ(m.noise, int8_t{robot_sensors_t::NOISE_MODEL});
  }
  const Stats s = Of(x);
  EXPECT_NEAR(s.sd, 5.4638e-3, 5.4638e-3 * 0.02);  // 2 %: 20 000 samples give sd to 0.5 %
  EXPECT_NEAR(s.mean, 0, 4 * 5.4638e-3 / std::sqrt(20000.0));
}

TEST(NoiseModel, TheBiasIsConstantWithinAnEpisodeAndDrawnPerSeed) {
  const double sigma = 0.01;
  NoiseModel noise(Only("accel_bias_sigma", sigma), kH);
  std::vector<double> first;
  for (uint64_t seed = 0; seed < 4000; ++seed) {
    noise.Reset(seed);
    robot_sensors_t a = ZeroReading(), b = ZeroReading();
    noise.Corrupt(false, &a);
    for (int i = 0; i < 10; ++i) {
      b = ZeroReading();
      noise.Corrupt(true, &b);
    }
    EXPECT_EQ(a.accelerometer[1], b.accelerometer[1]) << "no walk, no white noise: constant";
    EXPECT_EQ(a.accelerometer[1], noise.accel_bias()[1]);
    first.push_back(a.accelerometer[0]);
  }
  EXPECT_NEAR(Of(first).sd, sigma, sigma * 0.05);
  noise.Reset(3);
  const double again = noise.accel_bias()[0];
  noise.Reset(3);
  EXPECT_EQ(noise.accel_bias()[0], again);
  EXPECT_EQ(again, first[3]);
}

TEST(NoiseModel, TheBiasWalksBySqrtTime) {
  // After 500 steps (1 s) a walk of density w has moved by w sqrt(1 s) (sd over episodes).
  const double w = 1e-3;
  NoiseModel noise(Only("gyro_bias_walk", w), kH);
  std::vector<double> after;
  for (uint64_t seed = 0; seed < 2000; ++seed) {
    noise.Reset(seed);
    robot_sensors_t m = ZeroReading();
    noise.Corrupt(false, &m);
    EXPECT_EQ(m.gyro[0], 0) << "the reset reading has not walked";
    for (int i = 0; i < 500; ++i) {
      m = ZeroReading();
      noise.Corrupt(true, &m);
    }
    after.push_back(m.gyro[0]);
  }
  EXPECT_NEAR(Of(after).sd, w, w * 0.08);
}

TEST(NoiseModel, EncodersReadTheNearestTick) {
  NoiseModel noise(Only("encoder_resolution", 0.01), kH);
  noise.Reset(0);
  robot_sensors_t m = ZeroReading(4);
  m.joint_pos = {0.01234, 0.016, -0.016, 0.004999};
  m.joint_vel = {0.3, -0.3, 0, 1};
  noise.Corrupt(true, &m);
  EXPECT_NEAR(m.joint_pos[0], 0.01, 1e-15);
  EXPECT_NEAR(m.joint_pos[1], 0.02, 1e-15);
  EXPECT_NEAR(m.joint_pos[2], -0.02, 1e-15);
  EXPECT_EQ(m.joint_pos[3], 0.0);
  EXPECT_EQ(m.joint_vel, (std::vector<double>{0.3, -0.3, 0, 1})) << "no velocity noise asked";
}

TEST(NoiseModel, TheOrientationsYawDriftsAtTheEpisodesRate) {
  NoiseModel noise(Only("orientation_yaw_drift", 0.01), kH);
  noise.Reset(5);
  robot_sensors_t m = ZeroReading();
  double at_one_second = 0;
  for (int i = 1; i <= 1000; ++i) {
    m = ZeroReading();
    noise.Corrupt(true, &m);
    if (i == 500) at_one_second = noise.yaw_error();
  }
  // yaw = rate * steps * h: linear in time, at a rate drawn once; an identity orientation then
  // reads (cos(yaw/2), 0, 0, sin(yaw/2)).
  const double yaw = noise.yaw_error();
  EXPECT_NE(yaw, 0);
  EXPECT_NEAR(yaw, 2 * at_one_second, 1e-15);
  EXPECT_NEAR(m.orientation[0], std::cos(yaw / 2), 1e-12);
  EXPECT_NEAR(m.orientation[3], std::sin(yaw / 2), 1e-12);
  EXPECT_NEAR(m.orientation[1], 0, 1e-15);
}

TEST(NoiseModel, DropsHappenAtTheConfiguredRateAndRepeatFromTheSeed) {
  NoiseModel a(Only("drop_probability", 0.1), kH), b(Only("drop_probability", 0.1), kH);
  a.Reset(11);
  b.Reset(11);
  int dropped = 0;
  const int n = 100000;
  for (int i = 0; i < n; ++i) {
    const bool da = a.Drop();
    ASSERT_EQ(da, b.Drop());
    dropped += da;
  }
  // n p = 10 000, sd sqrt(n p (1 - p)) = 94.9.
  EXPECT_NEAR(dropped, 10000, 4 * 94.9);
}

TEST(NoiseSpecJson, OffDefaultAndAMapOverridingTheDefaults) {
  EXPECT_EQ(NoiseSpecFromJson("off"), NoiseSpec::Off());
  EXPECT_EQ(NoiseSpecFromJson("default"), NoiseSpec{});
  NoiseSpec expected;
  expected.drop_probability = 0.1;
  expected.encoder_resolution = 0;
  EXPECT_EQ(NoiseSpecFromJson({{"drop_probability", 0.1}, {"encoder_resolution", 0}}), expected);
  EXPECT_EQ(NoiseSpecFromJson(Describe(expected)), expected) << "Describe reads back";
  NoiseSpec off_with_drops = NoiseSpec::Off();
  off_with_drops.drop_probability = 0.2;
  EXPECT_EQ(NoiseSpecFromJson({{"drop_probability", 0.2}}, NoiseSpec::Off()), off_with_drops);
}

std::string ErrorOf(const nlohmann::json& j) {
  try {
    NoiseSpecFromJson(j);
  } catch (const NoiseError& e) {
    return e.what();
  }
  return "";
}

TEST(NoiseSpecJson, BadValuesNameTheKeyAndTheAllowedRange) {
  EXPECT_EQ(ErrorOf({{"drop_probability", 1.5}}),
            "sensor_noise.drop_probability: 1.5 is outside [0, 0.99] per message");
  EXPECT_EQ(ErrorOf({{"gyro_noise_density", -1}}),
            "sensor_noise.gyro_noise_density: -1 is outside [0, 0.1] rad/s/sqrt(Hz)");
  EXPECT_EQ(ErrorOf({{"gyro_bias_walk", "big"}})
                .rfind("sensor_noise.gyro_bias_walk: expected a "
                       "number in [0, 0.1] rad/s/sqrt(s)",
                       0),
            0u);
  EXPECT_EQ(ErrorOf({{"gyro_nosie", 1}})
                .rfind("sensor_noise.gyro_nosie: unknown key; allowed: "
                       "gyro_noise_density, ",
                       0),
            0u);
  EXPECT_EQ(ErrorOf("loud").rfind("sensor_noise: expected off, default or a map", 0), 0u);
}

TEST(CheckSensors, APushReadingPassesAndEachDefectIsNamed) {
  const model::ModelPtr m = model::LoadModel(model::ResolveScene("push"));
  model::DataPtr d = model::MakeData(m.get());
  mj_forward(m.get(), d.get());
  SensorReader reader(m.get());
  robot_sensors_t good{};
  reader.Read(d.get(), false, &good);
  const int64_t fp = model::InterfaceFingerprint(m.get());
  good.model_fingerprint = fp;
  const SensorLayout& layout = reader.layout();
  EXPECT_TRUE(state::CheckSensors(good, m.get(), layout, fp).ok())
      << state::CheckSensors(good, m.get(), layout, fp).detail;

  auto rejection = [&](auto mutate) {
    robot_sensors_t bad = good;
    mutate(&bad);
    return std::string(
        state::RejectionName(state::CheckSensors(bad, m.get(), layout, fp).rejection));
  };
  EXPECT_EQ(rejection([](robot_sensors_t* s) { s->model_fingerprint ^= 1; }), "wrong_model");
  EXPECT_EQ(rejection([](robot_sensors_t* s) {
              s->num_joints = 18;
              s->joint_pos.pop_back();
              s->joint_vel.pop_back();
            }),
            "wrong_size");
  EXPECT_EQ(rejection([](robot_sensors_t* s) { s->joint_vel.pop_back(); }), "wrong_size");
  EXPECT_EQ(rejection([](robot_sensors_t* s) {
              s->num_object_qvel = 0;
              s->object_qvel.clear();
            }),
            "wrong_size");
  EXPECT_EQ(rejection([](robot_sensors_t* s) { s->mocap_quat[0].pop_back(); }), "wrong_size");
  EXPECT_EQ(rejection([](robot_sensors_t* s) { s->gyro[1] = std::nan(""); }), "non_finite");
  EXPECT_EQ(rejection([](robot_sensors_t* s) { s->object_qpos[2] = INFINITY; }), "non_finite");
  EXPECT_EQ(rejection([](robot_sensors_t* s) { s->orientation[0] = 2; }), "bad_value");
  EXPECT_EQ(rejection([](robot_sensors_t* s) { s->noise = 9; }), "bad_value");
  EXPECT_EQ(rejection([](robot_sensors_t* s) { s->physics_step = -1; }), "bad_value");
  // Without an orientation its values are not read.
  EXPECT_EQ(rejection([](robot_sensors_t* s) {
              s->has_orientation = 0;
              s->orientation[0] = 0;
            }),
            "none");
}

}  // namespace
}  // namespace hbmpc::sensors
