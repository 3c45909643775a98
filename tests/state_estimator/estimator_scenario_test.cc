// The state_estimator process on a private bus: sensors in, estimates out with the sim's state seq
// and handshake, hostile and wrong messages rejected and counted in its heartbeat, a clean exit.

#include <gtest/gtest.h>
#include <mujoco/mujoco.h>
#include <unistd.h>

#include <filesystem>
#include <lcm/lcm-cpp.hpp>
#include <map>
#include <vector>

#include "bus/bus.h"
#include "hbmpc_msgs/heartbeat_t.hpp"
#include "hbmpc_msgs/robot_state_t.hpp"
#include "model/model.h"
#include "tests/state_estimator/mujoco_sensors.h"
#include "tests/support/bus_wait.h"
#include "tests/support/heartbeat_counter.h"
#include "tests/support/process.h"

namespace hbmpc::state_estimator {
namespace {

TEST(EstimatorScenarioTest, EstimatesSensorsAndCountsWhatItRejects) {
  const std::string url = hbmpc::testing::TestBusUrl(7961);
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "hbmpc_estimator_test";
  std::filesystem::create_directories(dir);
  hbmpc::testing::Process estimator({hbmpc::testing::BinPath("state_estimator"), "--lcm-url", url,
                                     "--scene", "stand", "--heartbeat-period", "0.1"},
                                    (dir / "state_estimator.log").string());

  bus::Bus bus(url);
  std::vector<hbmpc_msgs::robot_state_t> states;
  hbmpc_msgs::heartbeat_t last_heartbeat;
  bool heard = false;
  bus.Subscribe<hbmpc_msgs::robot_state_t>(
      "HBMPC_STATE_ESTIMATE", "state",
      [&](const hbmpc_msgs::robot_state_t& s) { states.push_back(s); });
  bus.Subscribe<hbmpc_msgs::heartbeat_t>("HBMPC_HEARTBEAT", "heartbeat",
                                         [&](const hbmpc_msgs::heartbeat_t& h) {
                                           if (h.process != "state_estimator") return;
                                           last_heartbeat = h;
                                           heard = true;
                                         });
  ASSERT_TRUE(hbmpc::testing::HandleUntil(
      bus, [&] { return heard; }, 20.0))
      << "no heartbeat; see " << (dir / "state_estimator.log");

  lcm::LCM raw(url);
  // Hostile bytes, then a message of another model, then 40 good steps (a state every 10th).
  const uint8_t garbage[] = {0xde, 0xad, 0xbe, 0xef, 1, 2, 3};
  for (int i = 0; i < 3; ++i) raw.publish("HBMPC_SENSORS", garbage, sizeof(garbage));
  const model::ModelPtr m = model::LoadModel(model::AssetsDir() + "/scenes/stand.xml");
  model::DataPtr d = model::MakeData(m.get());
  mj_resetDataKeyframe(m.get(), d.get(), mj_name2id(m.get(), mjOBJ_KEY, "home"));
  const RobotLayout l = MakeRobotLayout(m.get());
  hbmpc_msgs::robot_sensors_t other =
      testing::ToMessage(m.get(), d.get(), l, testing::Now(m.get(), d.get(), l), 3, 0, 0, true);
  other.model_fingerprint += 1;
  raw.publish("HBMPC_SENSORS", &other);
  for (int step = 0; step < 40; ++step) {
    SensorReading r;
    if (step == 0) {
      r = testing::Now(m.get(), d.get(), l);
    } else {
      mju_copy(d->ctrl, m->key_ctrl, m->nu);
      r = testing::Step(m.get(), d.get(), l);
    }
    const bool boundary = step % 10 == 0;
    const hbmpc_msgs::robot_sensors_t msg = testing::ToMessage(
        m.get(), d.get(), l, r, 3, step, boundary ? 100 + step / 10 : -1, boundary);
    raw.publish("HBMPC_SENSORS", &msg);
    usleep(2000);  // 500 Hz, as the sim publishes in real time
  }
  ASSERT_TRUE(hbmpc::testing::HandleUntil(
      bus,
      [&] {
        // The heartbeat that has counted every message, not one sent halfway through them.
        return states.size() >= 4 &&
               hbmpc::testing::Counter(last_heartbeat, "estimates_published") >= 4 &&
               hbmpc::testing::Counter(last_heartbeat, "sensors_received") >= 41;
      },
      10.0));
  ASSERT_EQ(states.size(), 4u);
  for (size_t i = 0; i < states.size(); ++i) {
    EXPECT_EQ(states[i].seq, static_cast<int64_t>(100 + i));  // the sim's state seq
    EXPECT_EQ(states[i].physics_step, static_cast<int64_t>(10 * i));
    EXPECT_TRUE(states[i].awaiting_plan);
    EXPECT_EQ(states[i].episode_id, 3);
    EXPECT_EQ(states[i].nq, m->nq);
    EXPECT_EQ(static_cast<int>(states[i].source),
              static_cast<int>(hbmpc_msgs::robot_state_t::SOURCE_ESTIMATE));
    EXPECT_TRUE(states[i].trusted);  // from the episode's physics step 0: the reset state
  }
  EXPECT_NEAR(states[3].qpos[2], d->qpos[2], 0.01);
  EXPECT_EQ(hbmpc::testing::Counter(last_heartbeat, "sensors_undecodable"), 3);
  EXPECT_EQ(hbmpc::testing::Counter(last_heartbeat, "sensors_rejected_wrong_model"), 1);
  EXPECT_EQ(hbmpc::testing::Counter(last_heartbeat, "sensors_received"), 41);
  EXPECT_EQ(hbmpc::testing::Counter(last_heartbeat, "estimator_reinitialised_start"), 1);
  EXPECT_EQ(last_heartbeat.state, static_cast<int>(hbmpc_msgs::heartbeat_t::RUNNING));
  EXPECT_EQ(estimator.Stop(), 0);
}

}  // namespace
}  // namespace hbmpc::state_estimator
