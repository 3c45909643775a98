// sim_server as a real process on a private bus, driven by the scripted planner and this test.

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstring>
#include <map>
#include <memory>
#include <random>

#include "bus/bus.h"
#include "bus/clock.h"
#include "hbmpc_msgs/episode_command_t.hpp"
#include "hbmpc_msgs/heartbeat_t.hpp"
#include "hbmpc_msgs/plan_t.hpp"
#include "hbmpc_msgs/robot_state_t.hpp"
#include "tests/support/bus_wait.h"
#include "tests/support/process.h"

namespace hbmpc {
namespace {

using hbmpc_msgs::episode_command_t;
using hbmpc_msgs::heartbeat_t;
using hbmpc_msgs::plan_t;
using hbmpc_msgs::robot_state_t;
using testing::BinPath;
using testing::HandleUntil;
using testing::Process;

struct Received {
  robot_state_t state;
  double wall_s;
};

// One sim_server + scripted_planner system and a test bus attached to it.
class System {
 public:
  System(int port, const std::string& clock, const std::vector<std::string>& sim_flags = {},
         const std::vector<std::string>& planner_flags = {})
      : url_(testing::TestBusUrl(port)), bus_(url_) {
    bus_.Subscribe<robot_state_t>(
        "HBMPC_STATE", "state",
        [this](const robot_state_t& s) {
          states_.push_back({s, bus::MonotonicSeconds()});
        },
        10000);
    bus_.Subscribe<heartbeat_t>("HBMPC_HEARTBEAT", "heartbeat",
                                [this](const heartbeat_t& h) { heartbeats_[h.process] = h; });
    std::vector<std::string> planner = {BinPath("scripted_planner"), "--lcm-url", url_};
    planner.insert(planner.end(), planner_flags.begin(), planner_flags.end());
    planner_ = std::make_unique<Process>(planner);
    std::vector<std::string> sim = {BinPath("sim_server"), "--lcm-url", url_, "--clock", clock};
    sim.insert(sim.end(), sim_flags.begin(), sim_flags.end());
    sim_ = std::make_unique<Process>(sim);
    const bool ready = HandleUntil(
        bus_,
        [&] { return heartbeats_.count("sim_server") && heartbeats_.count("scripted_planner"); },
        20.0);
    if (!ready) throw std::runtime_error("sim_server and scripted_planner did not report ready");
  }

  void Command(int8_t command, int64_t episode, int64_t seed = 0) {
    episode_command_t c{};
    c.utime = bus::WallMicros();
    c.command = command;
    c.episode_id = episode;
    c.keyframe = "home";
    c.seed = seed;
    c.reset_noise = 0.01;
    bus_.Publish("HBMPC_EPISODE_COMMAND", &c);
  }

  // Resets with the seed, starts, and records states until sim time reaches seconds; then stops the
  // episode unless keep_running.
  void RunEpisode(int64_t episode, int64_t seed, double seconds, double timeout_s,
                  bool keep_running = false) {
    Command(episode_command_t::RESET, episode, seed);
    HandleUntil(
        bus_, [&] { return LastEpisode() == episode; }, 5.0);
    states_.clear();
    Command(episode_command_t::START, episode);
    const bool done = HandleUntil(
        bus_, [&] { return !states_.empty() && states_.back().state.time >= seconds - 1e-9; },
        timeout_s);
    if (!keep_running) Command(episode_command_t::STOP, episode);
    ASSERT_TRUE(done) << "episode did not reach " << seconds << " s of sim time";
  }

  int64_t LastEpisode() const { return states_.empty() ? -1 : states_.back().state.episode_id; }

  int64_t SimCounter(const std::string& name) { return Counter("sim_server", name); }
  int64_t PlannerCounter(const std::string& name) { return Counter("scripted_planner", name); }

  int64_t Counter(const std::string& process, const std::string& name) {
    const auto& h = heartbeats_.at(process);
    for (int i = 0; i < h.num_counters; ++i) {
      if (h.counter_names[i] == name) return h.counter_values[i];
    }
    return 0;
  }

  // Waits for a sim heartbeat published after now.
  bool FreshSimHeartbeat(double timeout_s) {
    const int64_t after = bus::WallMicros();
    return HandleUntil(
        bus_,
        [&] { return heartbeats_.count("sim_server") && heartbeats_["sim_server"].utime > after; },
        timeout_s);
  }

  int StopAll() {
    const int planner = planner_->Stop();
    const int sim = sim_->Stop();
    return planner == 0 && sim == 0 ? 0 : 1;
  }

  bus::Bus& bus() { return bus_; }
  std::vector<Received>& states() { return states_; }
  Process& sim() { return *sim_; }
  Process& planner() { return *planner_; }

 private:
  std::string url_;
  bus::Bus bus_;
  std::vector<Received> states_;
  std::map<std::string, heartbeat_t> heartbeats_;
  std::unique_ptr<Process> planner_;
  std::unique_ptr<Process> sim_;
};

// The states that awaited a plan up to physics step last_step. (The sim may take a few more steps
// before the STOP that ends a run arrives; those are not part of the comparison.)
std::vector<robot_state_t> AwaitingStates(const std::vector<Received>& all, int64_t last_step) {
  std::vector<robot_state_t> out;
  for (const auto& r : all) {
    if (r.state.awaiting_plan && r.state.physics_step <= last_step) out.push_back(r.state);
  }
  return out;
}

bool BitEqual(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0;
}

TEST(SimServerScenario, LockstepRerunWithTheSameSeedIsBitIdentical) {
  std::vector<std::vector<robot_state_t>> runs;
  for (int64_t seed : {7, 7, 8}) {
    System system(7701, "lockstep", {"--plan-every", "10", "--publish-every", "10"});
    system.RunEpisode(1, seed, 1.0, 60.0);
    runs.push_back(AwaitingStates(system.states(), 500));
    EXPECT_EQ(system.StopAll(), 0);
  }
  ASSERT_EQ(runs[0].size(), 51u);  // physics steps 0, 10, ..., 500
  ASSERT_EQ(runs[1].size(), 51u);
  for (size_t i = 0; i < runs[0].size(); ++i) {
    const auto& a = runs[0][i];
    const auto& b = runs[1][i];
    ASSERT_EQ(a.physics_step, b.physics_step);
    EXPECT_EQ(a.physics_step, static_cast<int64_t>(10 * i));
    ASSERT_TRUE(BitEqual(a.qpos, b.qpos)) << "qpos differs at step " << a.physics_step;
    ASSERT_TRUE(BitEqual(a.qvel, b.qvel)) << "qvel differs at step " << a.physics_step;
    ASSERT_TRUE(BitEqual(a.ctrl, b.ctrl)) << "ctrl differs at step " << a.physics_step;
    ASSERT_TRUE(BitEqual(a.sensordata, b.sensordata));
    if (i > 0) {
      EXPECT_EQ(int{a.control_source}, int{robot_state_t::CONTROL_PLAN});
    }
  }
  // The comparison can fail: another seed gives another trajectory.
  EXPECT_FALSE(BitEqual(runs[0].back().qpos, runs[2].back().qpos));
}

// The physics steps (of the states published after them) at which the applied plan changed.
std::vector<int64_t> PlanChanges(const std::vector<Received>& all, int64_t last_step) {
  std::vector<int64_t> changes;
  int64_t applied = -1, seen_step = -1;
  for (const auto& r : all) {
    const robot_state_t& s = r.state;
    if (s.physics_step <= seen_step || s.physics_step > last_step) continue;  // resends
    seen_step = s.physics_step;
    if (s.applied_plan_seq != applied) changes.push_back(s.physics_step);
    applied = s.applied_plan_seq;
  }
  return changes;
}

TEST(SimServerScenario, LockstepPlanDelayHoldsEachPlanBackByThatManySteps) {
  // plan_every 10: the plan answering the state at step b takes over for the step after b + delay,
  // so the state published after step b + delay + 1 is the first to name it. 13 is longer than
  // the planning period: the next boundary's state goes out while the plan before is still held.
  // The scripted planner answers only the awaited states, as mpc_server does in lockstep.
  for (int delay : {0, 3, 13}) {
    System system(
        7704, "lockstep",
        {"--plan-every", "10", "--publish-every", "1", "--plan-delay-steps", std::to_string(delay)},
        {"--period-ms", "1e9"});
    system.RunEpisode(1, 7, 0.2, 60.0);
    const std::vector<int64_t> changes = PlanChanges(system.states(), 100);
    ASSERT_GE(changes.size(), 8u) << "delay " << delay;
    EXPECT_EQ(changes.front(), delay + 1) << "delay " << delay;
    for (size_t i = 1; i < changes.size(); ++i) {
      EXPECT_EQ(changes[i] - changes[i - 1], 10) << "delay " << delay << ", change " << i;
    }
    EXPECT_EQ(system.SimCounter("delayed_plan_rejected_duplicate"), 0);
    EXPECT_EQ(system.StopAll(), 0);
  }
}

TEST(SimServerScenario, RealtimeKeepsSimTimeWithinOnePercentOfWallTime) {
  System system(7702, "realtime", {"--publish-every", "10"}, {"--period-ms", "20"});
  system.RunEpisode(1, 3, 10.0, 30.0);
  const auto& states = system.states();
  ASSERT_GE(states.size(), 400u);
  // Skip the first second: start-up of the subscriptions, not pacing.
  size_t first = 0;
  while (states[first].state.time < 1.0) ++first;
  const double sim_elapsed = states.back().state.time - states[first].state.time;
  const double wall_elapsed = states.back().wall_s - states[first].wall_s;
  EXPECT_NEAR(sim_elapsed / wall_elapsed, 1.0, 0.01)
      << "sim " << sim_elapsed << " s in " << wall_elapsed << " s of wall time";
  EXPECT_EQ(system.StopAll(), 0);
}

// Encodes msg into bytes.
template <class T>
std::vector<uint8_t> Encode(const T& msg) {
  std::vector<uint8_t> bytes(static_cast<size_t>(msg.getEncodedSize()));
  msg.encode(bytes.data(), 0, static_cast<int>(bytes.size()));
  return bytes;
}

TEST(SimServerScenario, MalformedMessagesOnEveryChannelAreCountedAndSurvived) {
  System system(7703, "realtime", {"--publish-every", "10"}, {"--period-ms", "20"});
  system.RunEpisode(1, 5, 1.0, 10.0, /*keep_running=*/true);  // plans keep flowing meanwhile
  ASSERT_TRUE(system.FreshSimHeartbeat(3.0));
  const int64_t accepted_before = system.SimCounter("plan_accepted");

  // A valid plan for this episode, as a template for bad ones.
  const robot_state_t& state = system.states().back().state;
  plan_t good{};
  good.utime = state.utime;
  good.answers_state_seq = state.seq;
  good.model_fingerprint = state.model_fingerprint;
  good.episode_id = state.episode_id;
  good.planner = "test";
  good.interpolation = plan_t::INTERP_ZERO;
  good.num_knots = 2;
  good.knot_times = {state.time, state.time + 1.0};
  good.nu = state.nu;
  good.actions = {state.ctrl, state.ctrl};
  good.num_feedback_knots = 0;

  // Paced so that neither the kernel's socket buffer nor LCM's subscription queues overflow: the
  // counts below must be exact.
  auto& lcm_bus = system.bus();
  int sent = 0;
  auto pace = [&] {
    if (++sent % 10 == 0) {
      lcm_bus.HandlePending();
      usleep(4000);
    }
  };
  std::mt19937 rng(1);
  const int kRandom = 300, kTruncated = 100, kEach = 50;
  lcm::LCM raw(system.bus().url());
  const std::vector<std::string> channels = {
      "HBMPC_PLAN",           "HBMPC_EPISODE_COMMAND", "HBMPC_STATE",       "HBMPC_HEARTBEAT",
      "HBMPC_EPISODE_STATUS", "HBMPC_PLANNER_STATUS",  "HBMPC_RUN_METADATA"};
  for (const auto& channel : channels) {
    for (int i = 0; i < kRandom; ++i) {
      std::vector<uint8_t> junk(1 + rng() % 2000);
      for (auto& b : junk) b = static_cast<uint8_t>(rng());
      raw.publish(channel, junk.data(), static_cast<unsigned>(junk.size()));
      pace();
    }
  }
  const std::vector<uint8_t> good_bytes = Encode(good);
  for (int i = 0; i < kTruncated; ++i) {
    const size_t len = 1 + rng() % (good_bytes.size() - 1);
    raw.publish("HBMPC_PLAN", good_bytes.data(), static_cast<unsigned>(len));
    pace();
  }
  plan_t wrong_model = good;
  wrong_model.model_fingerprint ^= 1;
  plan_t non_finite = good;
  non_finite.actions[1][3] = std::nan("");
  plan_t wrong_size = good;
  wrong_size.nu = good.nu - 1;
  for (auto& row : wrong_size.actions) row.pop_back();
  episode_command_t unknown{};
  unknown.command = 42;
  unknown.episode_id = 1;
  for (int i = 0; i < kEach; ++i) {
    raw.publish("HBMPC_PLAN", &wrong_model);
    raw.publish("HBMPC_PLAN", &non_finite);
    raw.publish("HBMPC_PLAN", &wrong_size);
    raw.publish("HBMPC_EPISODE_COMMAND", &unknown);
    pace();
  }

  // Still alive, still stepping under accepted plans, and every rejection counted.
  testing::HandleUntil(
      lcm_bus, [] { return false; }, 1.5);
  ASSERT_TRUE(system.FreshSimHeartbeat(3.0));
  EXPECT_TRUE(system.sim().Running());
  EXPECT_EQ(system.SimCounter("plan_undecodable"), kRandom + kTruncated);
  EXPECT_EQ(system.SimCounter("command_undecodable"), kRandom);
  EXPECT_EQ(system.SimCounter("plan_rejected_wrong_model"), kEach);
  EXPECT_EQ(system.SimCounter("plan_rejected_non_finite"), kEach);
  EXPECT_EQ(system.SimCounter("plan_rejected_wrong_size"), kEach);
  EXPECT_EQ(system.SimCounter("command_rejected_unknown_command"), kEach);
  EXPECT_GT(system.SimCounter("plan_accepted"), accepted_before + 10);
  // The planner heard the junk on the state channel too, and survived it.
  EXPECT_TRUE(system.planner().Running());
  EXPECT_EQ(system.PlannerCounter("state_undecodable"), kRandom);
  // And so did this test's own subscriptions (state and heartbeat channels).
  EXPECT_EQ(lcm_bus.counters().Get("state_undecodable"), kRandom);
  EXPECT_EQ(lcm_bus.counters().Get("heartbeat_undecodable"), kRandom);
  EXPECT_EQ(system.StopAll(), 0);
}

}  // namespace
}  // namespace hbmpc
