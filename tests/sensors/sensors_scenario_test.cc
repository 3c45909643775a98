// Issue 20, part 1, through `hbmpc run` with every process real: a lockstep iLQG Stand of 1 s
// whose sim also publishes what the robot's sensors measure. Exact sensors (sensor_noise: off)
// give one message per physics step whose encoders are the logged states' joint angles at the
// same step and which name the state of their step; with noise, a rerun gives the same messages
// bit for bit and drops exactly the messages the seed's drop stream says; publishing sensors
// changes no score.

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <string>
#include <system_error>
#include <vector>

#include "logger/decoded_log.h"
#include "model/model.h"
#include "sensors/noise.h"
#include "tests/support/hbmpc_run.h"
#include "tests/support/process.h"

namespace hbmpc {
namespace {

namespace fs = std::filesystem;
using hbmpc_msgs::robot_sensors_t;
using hbmpc_msgs::robot_state_t;
using testing::RunToEnd;
using testing::Slurp;

const fs::path& Root() {
  static const fs::path root = testing::ScratchRoot("sensors_test");
  return root;
}

struct Recorded {
  std::vector<robot_sensors_t> sensors;  // of the run's episode, in log order
  std::map<int64_t, robot_state_t> states_by_seq;
  int64_t episode_id = -1;
};

Recorded Load(const fs::path& out) {
  const logger::DecodedLog log = logger::LoadLog((out / "run.lcmlog").string(), bus::Channels{});
  Recorded r;
  for (const auto& e : log.events) {
    if (const auto* c = std::get_if<hbmpc_msgs::episode_command_t>(&e.message)) {
      if (c->command == hbmpc_msgs::episode_command_t::RESET) r.episode_id = c->episode_id;
    }
  }
  for (const auto& e : log.events) {
    if (const auto* s = std::get_if<robot_sensors_t>(&e.message)) {
      if (s->episode_id == r.episode_id) r.sensors.push_back(*s);
    } else if (const auto* st = std::get_if<robot_state_t>(&e.message)) {
      if (st->episode_id == r.episode_id) r.states_by_seq[st->seq] = *st;
    }
  }
  return r;
}

// The encoding without the wall clock: what must repeat bit for bit.
std::vector<uint8_t> SimClockBytes(robot_sensors_t m) {
  m.publish_wall_utime = 0;
  std::vector<uint8_t> bytes(static_cast<size_t>(m.getEncodedSize()));
  m.encode(bytes.data(), 0, static_cast<int>(bytes.size()));
  return bytes;
}

const std::string kStand =
    "task: stand\nplanner: ilqg\ncost: shaped\nclock: lockstep\nepisode_seconds: 1\nseed: 0\n";

// Measured: 10.5 s for its two runs and 9.4 s for the noisy pair, on 2 busy cores.
TEST(SensorsScenario, ExactSensorsReadEveryPhysicsStepAndNameTheirState) {
  const fs::path dir = Root() / "off", nominal = Root() / "nominal";
  ASSERT_EQ(RunToEnd(dir, kStand + "sensor_noise: off\n"), 0) << Slurp(dir / "hbmpc.log");
  ASSERT_EQ(RunToEnd(nominal, kStand), 0) << Slurp(nominal / "hbmpc.log");
  const nlohmann::json summary = testing::ReadJson(dir / "out/summary.json");
  // Publishing sensors changes nothing the episode does.
  EXPECT_EQ(summary["score"].dump(),
            testing::ReadJson(nominal / "out/summary.json")["score"].dump());
  EXPECT_EQ(summary["rewards"], testing::ReadJson(nominal / "out/summary.json")["rewards"]);
  EXPECT_FALSE(testing::ReadJson(nominal / "out/sim_summary.json").contains("sensors_published"));

  const Recorded r = Load(dir / "out");
  ASSERT_GE(r.episode_id, 0);
  const model::ModelPtr m = model::LoadModel(model::ResolveScene("stand"));
  // One message per physics step 0..500, and one more for each state the sim publishes again for
  // the same step: the reset state goes out before START and again awaiting its plan, the last
  // one again after STOP; each brings its reading, naming its own state.
  std::map<int64_t, std::vector<int64_t>> per_step;  // the states named, per physics step
  for (const robot_sensors_t& s : r.sensors) per_step[s.physics_step].push_back(s.state_seq);
  ASSERT_EQ(per_step.size(), 501u);
  EXPECT_EQ(per_step.begin()->first, 0);
  EXPECT_EQ(per_step.rbegin()->first, 500);
  for (const auto& [step, named_states] : per_step) {
    if (step > 0 && step < 500) {
      EXPECT_EQ(named_states.size(), 1u) << "step " << step;
    }
    if (named_states.size() > 1) {
      for (size_t i = 0; i < named_states.size(); ++i) {
        EXPECT_GE(named_states[i], 0) << "step " << step;
        if (i > 0) {
          EXPECT_GT(named_states[i], named_states[i - 1]) << "step " << step;
        }
      }
    }
  }
  int named = 0;
  std::map<int64_t, bool> state_named;
  for (const robot_sensors_t& s : r.sensors) {
    EXPECT_EQ(s.noise, int8_t{robot_sensors_t::NOISE_OFF});
    ASSERT_EQ(s.num_joints, m->nu);
    if (s.state_seq < 0) continue;
    // The state of the same physics step: its joint angles and velocities are the encoders.
    ASSERT_TRUE(r.states_by_seq.count(s.state_seq)) << "state " << s.state_seq << " not logged";
    const robot_state_t& st = r.states_by_seq.at(s.state_seq);
    ASSERT_EQ(st.physics_step, s.physics_step);
    EXPECT_EQ(st.awaiting_plan, s.awaiting_plan);
    EXPECT_EQ(st.utime, s.utime);
    for (int i = 0; i < m->nu; ++i) {
      const int joint = m->actuator_trnid[2 * i];
      EXPECT_EQ(s.joint_pos[static_cast<size_t>(i)], st.qpos[m->jnt_qposadr[joint]]);
      EXPECT_EQ(s.joint_vel[static_cast<size_t>(i)], st.qvel[m->jnt_dofadr[joint]]);
      EXPECT_EQ(s.ctrl[static_cast<size_t>(i)], st.ctrl[static_cast<size_t>(i)]);
    }
    state_named[s.state_seq] = true;
    ++named;
  }
  // Every state of the episode has its sensor message (none dropped: noise off).
  for (const auto& [seq, st] : r.states_by_seq) {
    EXPECT_TRUE(state_named.count(seq)) << "state " << seq << " (step " << st.physics_step << ")";
  }
  EXPECT_GE(named, 51);  // the lockstep boundaries 0, 10, ..., 500 at least
  const nlohmann::json sim = testing::ReadJson(dir / "out/sim_summary.json");
  EXPECT_EQ(sim["sensors_dropped"], 0);
  std::printf("sensors: %zu messages, %d naming a state; sim %.1f us a step on sensors\n",
              r.sensors.size(), named, sim["sensors_us_per_step"].get<double>());
  if (!::testing::Test::HasFailure()) {
    std::error_code ignored;
    fs::remove_all(dir, ignored);
    fs::remove_all(nominal, ignored);
  }
}

TEST(SensorsScenario, NoisySensorsRepeatBitForBitAndDropWhatTheSeedSays) {
  const double p = 0.05;
  const std::string yaml = kStand + "sensor_noise: {drop_probability: 0.05}\n";
  const fs::path a = Root() / "noisy_a", b = Root() / "noisy_b";
  ASSERT_EQ(RunToEnd(a, yaml), 0) << Slurp(a / "hbmpc.log");
  ASSERT_EQ(RunToEnd(b, yaml), 0) << Slurp(b / "hbmpc.log");
  const Recorded ra = Load(a / "out"), rb = Load(b / "out");
  ASSERT_EQ(ra.sensors.size(), rb.sensors.size());
  for (size_t i = 0; i < ra.sensors.size(); ++i) {
    ASSERT_EQ(SimClockBytes(ra.sensors[i]), SimClockBytes(rb.sensors[i])) << "message " << i;
  }
  // The noise is really there: encoders on 14-bit ticks, not the states' angles.
  const model::ModelPtr m = model::LoadModel(model::ResolveScene("stand"));
  int differing = 0;
  for (const robot_sensors_t& s : ra.sensors) {
    EXPECT_EQ(s.noise, int8_t{robot_sensors_t::NOISE_MODEL});
    if (s.state_seq < 0) continue;
    const robot_state_t& st = ra.states_by_seq.at(s.state_seq);
    const int joint = m->actuator_trnid[0];
    differing += s.joint_pos[0] != st.qpos[m->jnt_qposadr[joint]];
  }
  EXPECT_GT(differing, 0);

  // The drops: one draw per message offered from the episode seed's drop stream, but a reading
  // that goes with a state awaiting its plan is never dropped (the lockstep sim waits on it).
  std::set<int64_t> with_sensors;
  for (const robot_sensors_t& s : ra.sensors) {
    if (s.state_seq >= 0) with_sensors.insert(s.state_seq);
  }
  int awaited = 0;
  for (const auto& [seq, st] : ra.states_by_seq) {
    if (!st.awaiting_plan) continue;
    ++awaited;
    EXPECT_TRUE(with_sensors.count(seq)) << "the awaited state " << seq << " has no sensors";
  }
  EXPECT_GT(awaited, 40);
  const nlohmann::json sim = testing::ReadJson(a / "out/sim_summary.json");
  const int64_t sim_dropped = sim["sensors_dropped"].get<int64_t>();
  // Within statistics: ~1004 messages offered at 5 %, sd sqrt(1004 * 0.05 * 0.95) = 6.9.
  const double offered = static_cast<double>(ra.sensors.size() + static_cast<size_t>(sim_dropped));
  EXPECT_NEAR(static_cast<double>(sim_dropped), p * offered, 4 * std::sqrt(offered * p * (1 - p)));
  // logger report counts the same: the physics steps missing between the episode's messages.
  const fs::path report = a / "report.json";
  testing::Process rep({testing::BinPath("logger"), "report", (a / "out/run.lcmlog").string(),
                        "--out", report.string()},
                       (a / "report.log").string());
  ASSERT_EQ(rep.Wait(60).value_or(-1), 0) << Slurp(a / "report.log");
  const nlohmann::json sensors = testing::ReadJson(report)["log"]["sensors"];
  EXPECT_EQ(sensors["messages"], ra.sensors.size());
  EXPECT_EQ(sensors["sequence_gaps"], 0);
  EXPECT_EQ(sensors["rejected"], 0);
  // Every drop leaves its physics step missing between the episode's messages, but those of the
  // start-up state's reading, of a repeat of the reset state's and after the episode's last
  // message (a run of trues: at most 3 at 5 %).
  EXPECT_LE(sensors["physics_steps_missing"].get<int64_t>(), sim_dropped);
  EXPECT_GE(sensors["physics_steps_missing"].get<int64_t>(), sim_dropped - 5);
  std::printf("noisy sensors: %zu messages, %lld dropped\n", ra.sensors.size(),
              static_cast<long long>(sim_dropped));
  EXPECT_EQ(testing::ReadJson(a / "out/summary.json")["score"].dump(),
            testing::ReadJson(b / "out/summary.json")["score"].dump());
  if (!::testing::Test::HasFailure()) {
    std::error_code ignored;
    fs::remove_all(Root(), ignored);
  }
}

// In real time the sim publishes a state after every physics step, and each sensor message goes
// out with it, naming it; only the noise model drops messages (none with noise off).
TEST(SensorsScenario, InRealTimeEveryStepsReadingGoesOutWithItsState) {
  const fs::path dir = Root() / "realtime";
  ASSERT_EQ(RunToEnd(dir,
                     "task: stand\nplanner: ilqg\ncost: shaped\nclock: realtime\n"
                     "episode_seconds: 1\nseed: 0\nsensor_noise: off\n"),
            0)
      << Slurp(dir / "hbmpc.log");
  const Recorded r = Load(dir / "out");
  const model::ModelPtr m = model::LoadModel(model::ResolveScene("stand"));
  ASSERT_GE(r.sensors.size(), 500u);
  int64_t previous_step = -1, with_state = 0, missing = 0;
  for (const robot_sensors_t& s : r.sensors) {
    if (previous_step >= 0 && s.physics_step > previous_step) {
      missing += s.physics_step - previous_step - 1;
    }
    previous_step = std::max(previous_step, s.physics_step);
    const auto state = r.states_by_seq.find(s.state_seq);
    if (state == r.states_by_seq.end()) continue;
    ++with_state;
    EXPECT_EQ(state->second.physics_step, s.physics_step);
    EXPECT_EQ(s.joint_pos[3], state->second.qpos[m->jnt_qposadr[m->actuator_trnid[6]]]);
  }
  // The logger may lose a datagram on a loaded machine; the sim sent every one.
  const nlohmann::json sim = testing::ReadJson(dir / "out/sim_summary.json");
  EXPECT_EQ(sim["sensors_dropped"], 0);
  EXPECT_GE(sim["sensors_published"].get<int64_t>(), sim["physics_steps"].get<int64_t>());
  EXPECT_LE(missing, 5) << "of " << r.sensors.size();
  EXPECT_GE(with_state, static_cast<int64_t>(r.sensors.size()) - 5);
  std::printf("realtime sensors: %zu messages, %lld with their state, %lld steps missing\n",
              r.sensors.size(), static_cast<long long>(with_state),
              static_cast<long long>(missing));
  if (!::testing::Test::HasFailure()) {
    std::error_code ignored;
    fs::remove_all(Root(), ignored);
  }
}

}  // namespace
}  // namespace hbmpc
