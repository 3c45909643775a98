// mpc_server as a real process on a private bus: this test plays the sim (valid states, and
// hostile ones) and checks that every valid awaiting state is answered, and that every bad message
// is counted and answered with nothing.

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <map>
#include <random>

#include "bus/bus.h"
#include "bus/clock.h"
#include "hbmpc_msgs/episode_command_t.hpp"
#include "hbmpc_msgs/heartbeat_t.hpp"
#include "hbmpc_msgs/plan_t.hpp"
#include "hbmpc_msgs/planner_status_t.hpp"
#include "hbmpc_msgs/robot_state_t.hpp"
#include "model/model.h"
#include "sim_server/simulation.h"
#include "tests/support/bus_wait.h"
#include "tests/support/process.h"

namespace hbmpc {
namespace {

using hbmpc_msgs::episode_command_t;
using hbmpc_msgs::heartbeat_t;
using hbmpc_msgs::plan_t;
using hbmpc_msgs::robot_state_t;

class MpcServerScenario : public ::testing::Test {
 protected:
  MpcServerScenario()
      : url_(testing::TestBusUrl(7711)),
        bus_(url_),
        sim_(model::LoadModel(model::ResolveScene("push"))) {
    bus_.Subscribe<plan_t>("HBMPC_PLAN", "plan", [this](const plan_t& p) { plans_.push_back(p); });
    bus_.Subscribe<hbmpc_msgs::planner_status_t>(
        "HBMPC_PLANNER_STATUS", "planner_status",
        [this](const hbmpc_msgs::planner_status_t& s) { statuses_.push_back(s); });
    bus_.Subscribe<heartbeat_t>("HBMPC_HEARTBEAT", "heartbeat",
                                [this](const heartbeat_t& h) { heartbeats_[h.process] = h; });
    sim_.Reset({.episode_id = 1, .seed = 1, .noise = 0.01, .target = std::array{0.8, 0.1, 1.0}});
  }
  void SetUp() override {
    // Sampling with few candidates keeps each answer cheap; the checks are about messages.
    std::vector<std::string> args{testing::BinPath("mpc_server"),
                                  "--lcm-url",
                                  url_,
                                  "--scene",
                                  "push",
                                  "--planner",
                                  "sampling",
                                  "--task",
                                  "push",
                                  "--threads",
                                  "1",
                                  "--setting",
                                  "num_candidates=2",
                                  "--setting",
                                  "horizon=0.2"};
    for (const std::string& arg : ModeArgs()) args.push_back(arg);
    planner_ = std::make_unique<testing::Process>(args);
    ASSERT_TRUE(testing::HandleUntil(
        bus_, [&] { return heartbeats_.count("mpc_server") > 0; }, 20));
  }
  void TearDown() override {
    if (planner_) planner_->Stop();
  }
  // The planner's mode flags (lockstep, 1 iteration per state, by default).
  virtual std::vector<std::string> ModeArgs() const { return {}; }

  robot_state_t State(int64_t seq) {
    robot_state_t s{};
    sim_.FillState(&s);
    s.seq = seq;
    s.awaiting_plan = true;
    return s;
  }
  int64_t Counter(const std::string& name) {
    const auto& h = heartbeats_.at("mpc_server");
    for (int i = 0; i < h.num_counters; ++i) {
      if (h.counter_names[i] == name) return h.counter_values[i];
    }
    return 0;
  }
  bool FreshHeartbeat() {
    const int64_t after = bus::WallMicros();
    return testing::HandleUntil(
        bus_, [&] { return heartbeats_["mpc_server"].utime > after; }, 5);
  }
  // Publishes state `seq` of the sim as it is and waits until the planner has answered it (its
  // `plans` th plan); with `step_first`, the sim steps once before.
  bool PlanState(lcm::LCM* raw, int64_t seq, size_t plans, bool step_first = false) {
    if (step_first) sim_.Step();
    const robot_state_t state = State(seq);
    raw->publish("HBMPC_STATE", &state);
    return testing::HandleUntil(
        bus_, [&] { return plans_.size() == plans; }, 10);
  }
  // A SET_TARGET like the task manager's re-announcement: no target, only parameters.
  static episode_command_t SetTarget(int64_t episode_id, std::vector<std::string> names,
                                     std::vector<double> values) {
    episode_command_t c{};
    c.command = episode_command_t::SET_TARGET;
    c.episode_id = episode_id;
    c.target[0] = c.target[1] = c.target[2] = NAN;
    c.num_params = static_cast<int32_t>(names.size());
    c.param_names = std::move(names);
    c.param_values = std::move(values);
    return c;
  }

  std::string url_;
  bus::Bus bus_;
  sim_server::Simulation sim_;
  std::unique_ptr<testing::Process> planner_;
  std::vector<plan_t> plans_;
  std::vector<hbmpc_msgs::planner_status_t> statuses_;
  std::map<std::string, heartbeat_t> heartbeats_;
};

TEST_F(MpcServerScenario, AnswersEveryAwaitingStateWithAPlanTaggedWithIt) {
  lcm::LCM raw(url_);
  for (int64_t seq = 0; seq < 5; ++seq) {
    robot_state_t s = State(seq);
    raw.publish("HBMPC_STATE", &s);
    ASSERT_TRUE(testing::HandleUntil(
        bus_, [&] { return plans_.size() == size_t(seq + 1); }, 10));
    const plan_t& p = plans_.back();
    EXPECT_EQ(p.answers_state_seq, seq);
    EXPECT_EQ(p.model_fingerprint, sim_.fingerprint());
    EXPECT_EQ(p.episode_id, 1);
    EXPECT_EQ(p.planner, "sampling");
    EXPECT_EQ(p.utime, s.utime);
    EXPECT_GE(p.num_knots, 1);
    EXPECT_EQ(p.knot_times[0], s.time);
    sim_.Step();
  }
  ASSERT_TRUE(testing::HandleUntil(
      bus_, [&] { return statuses_.size() == 5; }, 5));
  EXPECT_EQ(statuses_.back().plan_seq, plans_.back().seq);
  EXPECT_EQ(statuses_.back().iterations, 1);
  // A state that does not await a plan gets none in lockstep.
  robot_state_t quiet = State(10);
  quiet.awaiting_plan = false;
  raw.publish("HBMPC_STATE", &quiet);
  testing::HandleUntil(
      bus_, [] { return false; }, 0.5);
  EXPECT_EQ(plans_.size(), 5u);
}

class MpcServerThreeIterations : public MpcServerScenario {
  std::vector<std::string> ModeArgs() const override { return {"--iterations", "3"}; }
};

TEST_F(MpcServerThreeIterations, LockstepRunsExactlyTheIterationsAskedPerStateAndAnswersOnce) {
  lcm::LCM raw(url_);
  for (int64_t seq = 0; seq < 3; ++seq) {
    robot_state_t s = State(seq);
    raw.publish("HBMPC_STATE", &s);
    ASSERT_TRUE(testing::HandleUntil(
        bus_, [&] { return statuses_.size() == size_t(seq + 1); }, 10));
    EXPECT_EQ(statuses_.back().iterations, 3);
    EXPECT_EQ(statuses_.back().answers_state_seq, seq);
    sim_.Step();
  }
  // Then nothing more until the next state awaits a plan: one plan per state.
  testing::HandleUntil(
      bus_, [] { return false; }, 0.5);
  EXPECT_EQ(plans_.size(), 3u);
  EXPECT_EQ(statuses_.size(), 3u);
}

class MpcServerRealtime : public MpcServerScenario {
  std::vector<std::string> ModeArgs() const override { return {"--mode", "realtime"}; }

 protected:
  void ExpectIterationsOnTheNewestStatePublishedEachTime() {
    lcm::LCM raw(url_);
    robot_state_t first = State(0);
    first.awaiting_plan = false;  // realtime plans whether or not the sim waits
    raw.publish("HBMPC_STATE", &first);
    ASSERT_TRUE(testing::HandleUntil(
        bus_, [&] { return statuses_.size() >= 5; }, 10));
    sim_.Step();
    robot_state_t second = State(1);
    second.awaiting_plan = false;
    raw.publish("HBMPC_STATE", &second);
    ASSERT_TRUE(testing::HandleUntil(
        bus_,
        [&] {
          return !plans_.empty() && plans_.back().answers_state_seq == 1 && statuses_.size() >= 10;
        },
        10));
    testing::HandleUntil(
        bus_, [] { return false; }, 0.1);
    // One iteration per plan, a status for each, and the newest state answered from the moment it
    // arrived: never an older one after a newer.
    size_t matched = 0;
    int64_t newest = -1;
    for (const auto& status : statuses_) EXPECT_EQ(status.iterations, 1);
    for (const plan_t& p : plans_) {
      EXPECT_GE(p.answers_state_seq, newest);
      newest = std::max(newest, p.answers_state_seq);
      for (const auto& status : statuses_) matched += status.plan_seq == p.seq ? 1 : 0;
    }
    EXPECT_GE(matched + 2, plans_.size());  // the last plans' statuses may still be on the way
    EXPECT_EQ(newest, 1);
  }
};

// The same with real-time iterations (the newest state taken between an iteration's halves).
class MpcServerRealtimeSplit : public MpcServerRealtime {
  std::vector<std::string> ModeArgs() const override {
    return {"--mode", "realtime", "--split-iteration"};
  }
};

TEST_F(MpcServerRealtime, IteratesOnTheNewestStateAndPublishesAfterEveryIteration) {
  ExpectIterationsOnTheNewestStatePublishedEachTime();
}

TEST_F(MpcServerRealtimeSplit, IteratesOnTheNewestStateAndPublishesAfterEveryIteration) {
  ExpectIterationsOnTheNewestStatePublishedEachTime();
}

// An overtaken state never displaces a newer one, even while that one waits or is being planned
// (the realtime planner takes states mid-iteration): once seq 2 has arrived, no plan answers seq 1.
TEST_F(MpcServerRealtime, AnOvertakenStateNeverReplacesANewerOne) {
  lcm::LCM raw(url_);
  robot_state_t state = State(0);
  state.awaiting_plan = false;
  raw.publish("HBMPC_STATE", &state);
  ASSERT_TRUE(testing::HandleUntil(
      bus_, [&] { return statuses_.size() >= 3; }, 10));
  sim_.Step();
  robot_state_t newer = State(2), older = State(1);
  newer.awaiting_plan = older.awaiting_plan = false;
  raw.publish("HBMPC_STATE", &newer);
  raw.publish("HBMPC_STATE", &older);
  raw.publish("HBMPC_STATE", &newer);
  ASSERT_TRUE(testing::HandleUntil(
      bus_, [&] { return !plans_.empty() && plans_.back().answers_state_seq == 2; }, 10));
  testing::HandleUntil(
      bus_, [] { return false; }, 0.3);
  ASSERT_TRUE(FreshHeartbeat());
  EXPECT_EQ(Counter("state_stale"), 1);
  EXPECT_EQ(Counter("state_duplicate"), 1);
  for (const plan_t& p : plans_) EXPECT_NE(p.answers_state_seq, 1);
}

// fresh_state: every iteration starts on a state that arrived after the previous plan.
class MpcServerRealtimeFresh : public MpcServerRealtime {
  std::vector<std::string> ModeArgs() const override {
    return {"--mode", "realtime", "--fresh-state"};
  }
};

// A state every 5 ms, each iteration far shorter: without fresh_state the planner refines each
// state several times; with it each state is planned once, so no two plans answer the same one
// (a repeat would need 20 ms without a state, the wait's bound).
TEST_F(MpcServerRealtimeFresh, PlansEachStateOnceWhileTheyKeepComing) {
  lcm::LCM raw(url_);
  constexpr int kStates = 60;
  for (int seq = 0; seq < kStates; ++seq) {
    sim_.Step();
    robot_state_t state = State(seq);
    state.awaiting_plan = false;
    raw.publish("HBMPC_STATE", &state);
    testing::HandleUntil(
        bus_, [] { return false; }, 0.005);
  }
  testing::HandleUntil(
      bus_, [] { return false; }, 0.1);
  std::map<int64_t, int> plans_per_state;
  for (const plan_t& p : plans_) ++plans_per_state[p.answers_state_seq];
  int repeats = 0;
  // The last state is refined after every 20 ms wait from then on, as the next test checks.
  for (const auto& [seq, count] : plans_per_state) repeats += seq < kStates - 1 ? count - 1 : 0;
  EXPECT_GE(plans_per_state.size(), kStates / 3) << "the planner kept up with few states";
  EXPECT_LE(repeats, 2) << plans_.size() << " plans for " << plans_per_state.size() << " states";
}

// Without new states it goes on refining the last one, one iteration per wait.
TEST_F(MpcServerRealtimeFresh, RefinesTheLastStateWhenNoneArrives) {
  lcm::LCM raw(url_);
  robot_state_t state = State(0);
  state.awaiting_plan = false;
  raw.publish("HBMPC_STATE", &state);
  ASSERT_TRUE(testing::HandleUntil(
      bus_, [&] { return plans_.size() >= 5; }, 10));
  ASSERT_TRUE(FreshHeartbeat());
  EXPECT_GE(Counter("fresh_state_timeout"), 4);
  for (const plan_t& p : plans_) EXPECT_EQ(p.answers_state_seq, 0);
}

TEST_F(MpcServerScenario, RejectsAndCountsEveryBadMessageAndStillAnswersGoodOnes) {
  lcm::LCM raw(url_);
  std::mt19937 rng(3);
  const int kEach = 40;
  int sent = 0;
  auto pace = [&] {
    if (++sent % 10 == 0) {
      bus_.HandlePending();
      usleep(4000);
    }
  };
  const robot_state_t good = State(100);
  std::vector<uint8_t> bytes(static_cast<size_t>(good.getEncodedSize()));
  good.encode(bytes.data(), 0, static_cast<int>(bytes.size()));
  for (int i = 0; i < kEach; ++i) {
    std::vector<uint8_t> junk(1 + rng() % 3000);
    for (auto& b : junk) b = static_cast<uint8_t>(rng());
    raw.publish("HBMPC_STATE", junk.data(), static_cast<unsigned>(junk.size()));
    pace();
    raw.publish("HBMPC_EPISODE_COMMAND", junk.data(), static_cast<unsigned>(junk.size()));
    pace();
    raw.publish("HBMPC_STATE", bytes.data(), static_cast<unsigned>(1 + rng() % (bytes.size() - 1)));
    pace();
    robot_state_t wrong_model = good;
    wrong_model.model_fingerprint ^= 8;
    raw.publish("HBMPC_STATE", &wrong_model);
    pace();
    robot_state_t wrong_size = good;
    wrong_size.nv -= 1;
    wrong_size.qvel.pop_back();
    raw.publish("HBMPC_STATE", &wrong_size);
    pace();
    robot_state_t non_finite = good;
    non_finite.sensordata[5] = INFINITY;
    raw.publish("HBMPC_STATE", &non_finite);
    pace();
    episode_command_t bad_task{};
    bad_task.command = episode_command_t::RESET;
    bad_task.episode_id = 1;
    bad_task.task = "juggle";
    raw.publish("HBMPC_EPISODE_COMMAND", &bad_task);
    pace();
  }
  testing::HandleUntil(
      bus_, [] { return false; }, 1.0);
  ASSERT_TRUE(FreshHeartbeat());
  EXPECT_TRUE(planner_->Running());
  EXPECT_EQ(plans_.size(), 0u) << "a bad state was answered";
  EXPECT_EQ(Counter("state_undecodable"), 2 * kEach);  // random bytes and truncations
  EXPECT_EQ(Counter("command_undecodable"), kEach);
  EXPECT_EQ(Counter("state_rejected_wrong_model"), kEach);
  EXPECT_EQ(Counter("state_rejected_wrong_size"), kEach);
  EXPECT_EQ(Counter("state_rejected_non_finite"), kEach);
  EXPECT_EQ(Counter("command_rejected_bad_value"), kEach);

  robot_state_t s = State(200);
  raw.publish("HBMPC_STATE", &s);
  ASSERT_TRUE(testing::HandleUntil(
      bus_, [&] { return !plans_.empty(); }, 10));
  EXPECT_EQ(plans_.back().answers_state_seq, 200);
}

// A state no newer than the newest one taken is never planned from again, and is counted as what
// it is: a repeat of the same seq (a duplicate on the bus, or the lockstep sim re-sending the state
// it waits on) or an older one overtaken on the bus (stale).
TEST_F(MpcServerScenario, RepeatedAndOvertakenStatesAreCountedAndNotAnswered) {
  lcm::LCM raw(url_);
  const robot_state_t s5 = State(5);
  raw.publish("HBMPC_STATE", &s5);
  ASSERT_TRUE(testing::HandleUntil(
      bus_, [&] { return plans_.size() == 1; }, 10));
  raw.publish("HBMPC_STATE", &s5);
  const robot_state_t s3 = State(3);
  raw.publish("HBMPC_STATE", &s3);
  raw.publish("HBMPC_STATE", &s5);
  const robot_state_t s4 = State(4);
  raw.publish("HBMPC_STATE", &s4);
  const robot_state_t s7 = State(7);
  raw.publish("HBMPC_STATE", &s7);
  ASSERT_TRUE(testing::HandleUntil(
      bus_, [&] { return plans_.size() == 2; }, 10));
  testing::HandleUntil(
      bus_, [] { return false; }, 0.5);
  ASSERT_TRUE(FreshHeartbeat());
  EXPECT_EQ(Counter("state_duplicate"), 2);
  EXPECT_EQ(Counter("state_stale"), 2);
  ASSERT_EQ(plans_.size(), 2u);
  EXPECT_EQ(plans_[0].answers_state_seq, 5);
  EXPECT_EQ(plans_[1].answers_state_seq, 7);
}

// An estimator's state is read from the channel --state-channel names, and an untrusted one (the
// estimator initialising) is planned from by nothing: no plan, no status, a count and a DEGRADED
// heartbeat, until a trusted one comes.
class MpcServerOnEstimates : public MpcServerScenario {
  std::vector<std::string> ModeArgs() const override {
    return {"--state-channel", "HBMPC_STATE_ESTIMATE"};
  }
};

TEST_F(MpcServerOnEstimates, PlansNothingFromAnUntrustedStateAndSaysSo) {
  lcm::LCM raw(url_);
  robot_state_t truth = State(0);
  raw.publish("HBMPC_STATE", &truth);  // not the channel it reads
  testing::HandleUntil(
      bus_, [] { return false; }, 0.5);
  EXPECT_TRUE(plans_.empty());
  for (int64_t seq = 1; seq <= 3; ++seq) {
    robot_state_t untrusted = State(seq);
    untrusted.source = robot_state_t::SOURCE_ESTIMATE;
    untrusted.trusted = 0;
    raw.publish("HBMPC_STATE_ESTIMATE", &untrusted);
  }
  testing::HandleUntil(
      bus_, [] { return false; }, 0.5);
  EXPECT_TRUE(plans_.empty());
  EXPECT_TRUE(statuses_.empty());
  ASSERT_TRUE(FreshHeartbeat());
  EXPECT_EQ(Counter("state_untrusted"), 3);
  EXPECT_EQ(heartbeats_.at("mpc_server").state, +heartbeat_t::DEGRADED);
  EXPECT_NE(heartbeats_.at("mpc_server").detail.find("not trusted"), std::string::npos);

  robot_state_t trusted = State(4);
  trusted.source = robot_state_t::SOURCE_ESTIMATE;
  raw.publish("HBMPC_STATE_ESTIMATE", &trusted);
  ASSERT_TRUE(testing::HandleUntil(
      bus_, [&] { return plans_.size() == 1 && statuses_.size() == 1; }, 10));
  EXPECT_EQ(plans_[0].answers_state_seq, 4);
  EXPECT_EQ(statuses_[0].states_untrusted, 3);  // the status after the hold says how long it was
  ASSERT_TRUE(FreshHeartbeat());
  EXPECT_EQ(heartbeats_.at("mpc_server").state, +heartbeat_t::RUNNING);
  EXPECT_EQ(Counter("state_received"), 4);  // the truth on HBMPC_STATE was never received
}

// A command is checked whole before any of it is applied: a RESET the sim would refuse (its noise
// out of [0, 1]) does not reset the planner, and a non-finite parameter value leaves the valid
// ones before it unapplied too.
TEST_F(MpcServerScenario, ACommandWithABadNumberIsRejectedWholeAndChangesNothing) {
  lcm::LCM raw(url_);
  ASSERT_TRUE(PlanState(&raw, 0, 1));
  episode_command_t reset{};
  reset.command = episode_command_t::RESET;
  reset.episode_id = 2;
  reset.task = "push";
  reset.cost = "hb";
  for (const double noise : {double{NAN}, double{INFINITY}, 2.0, -0.5}) {
    reset.reset_noise = noise;
    raw.publish("HBMPC_EPISODE_COMMAND", &reset);
  }
  for (const double value : {double{NAN}, double{INFINITY}}) {
    const episode_command_t set_target =
        SetTarget(1, {"weight.posture", "weight.control"}, {0.5, value});
    raw.publish("HBMPC_EPISODE_COMMAND", &set_target);
  }
  ASSERT_TRUE(PlanState(&raw, 1, 2, /*step_first=*/true));
  ASSERT_TRUE(FreshHeartbeat());
  EXPECT_EQ(Counter("command_rejected_bad_value"), 6);
  EXPECT_EQ(Counter("command_accepted"), 0);
  EXPECT_EQ(Counter("cost_parameters_set"), 0);
  // Still in episode 1: the second state did not have to be joined again.
  EXPECT_EQ(Counter("episode_joined"), 1);
  EXPECT_EQ(plans_.back().episode_id, 1);
}

// A parameter name the cost does not know rejects the whole command (the valid name before it is
// not applied either), and a SET_TARGET of another episode is refused.
TEST_F(MpcServerScenario, AnUnknownParameterOrAnotherEpisodesTargetChangesNothing) {
  lcm::LCM raw(url_);
  ASSERT_TRUE(PlanState(&raw, 0, 1));
  for (const episode_command_t& command :
       {SetTarget(1, {"weight.posture", "weight.no_such_term"}, {0.5, 1.0}),
        SetTarget(7, {"weight.posture"}, {0.5}),
        SetTarget(1, {"weight.posture"}, {0.5})}) {  // the last, for this episode: taken
    raw.publish("HBMPC_EPISODE_COMMAND", &command);
  }
  ASSERT_TRUE(PlanState(&raw, 1, 2, /*step_first=*/true));
  ASSERT_TRUE(FreshHeartbeat());
  EXPECT_EQ(Counter("command_rejected_bad_value"), 1);
  EXPECT_EQ(Counter("command_rejected_other_episode"), 1);
  EXPECT_EQ(Counter("command_accepted"), 1);
  EXPECT_EQ(Counter("cost_parameters_set"), 1);
}

// The Push cost's target is the marker position of the state a plan answers: a target the sim has
// moved is in the planner's cost from the next plan on. With the hb cost the return is the mean of
// |1000 − r| ≈ 1000 + goal distance + 0.1·hand distance, so moving the marker shifts the return by
// the change in the box's distance to it (the box rests on the table over the 0.2 s horizon).
TEST_F(MpcServerScenario, PushPlansUseTheTargetOfTheStateTheyAnswer) {
  lcm::LCM raw(url_);
  episode_command_t reset{};
  reset.command = episode_command_t::RESET;
  reset.episode_id = 1;
  reset.task = "push";
  reset.cost = "hb";
  raw.publish("HBMPC_EPISODE_COMMAND", &reset);
  ASSERT_TRUE(testing::HandleUntil(
      bus_, [&] { return Counter("command_accepted") == 1; }, 5));

  const double* box = sim_.data()->sensordata + sim_.model()->nsensordata - 3;  // box_pos
  auto distance = [&](const std::array<double, 3>& t) {
    return std::hypot(box[0] - t[0], box[1] - t[1], box[2] - t[2]);
  };
  const std::array<double, 3> a = {0.8, 0.1, 1.0}, b = {0.95, -0.4, 1.0};
  std::vector<double> returns;
  for (const auto& target : {a, b}) {
    robot_state_t s = State(static_cast<int64_t>(returns.size()));
    s.mocap_pos[0].assign(target.begin(), target.end());
    raw.publish("HBMPC_STATE", &s);
    const size_t want = returns.size() + 1;
    ASSERT_TRUE(testing::HandleUntil(
        bus_, [&] { return statuses_.size() == want; }, 10));
    returns.push_back(statuses_.back().total_return);
  }
  EXPECT_GT(returns[0], 1000.0);
  EXPECT_NEAR(returns[1] - returns[0], distance(b) - distance(a), 0.02)
      << "returns " << returns[0] << " and " << returns[1];
}

}  // namespace
}  // namespace hbmpc
