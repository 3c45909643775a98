// The planner loop's schedule on hand-made state sequences: which states are planned for, with how
// many iterations, when a fresher state is taken, when it waits and when it publishes. A fake host
// records what the schedule asks of it, on a clock of its own (whole microseconds, so that a wait
// always ends): each iteration takes 10 ms, and a state arrives at the wall time the test gives.

#include "mpc_server/plan_schedule.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <deque>
#include <stdexcept>
#include <string>
#include <vector>

namespace hbmpc::mpc_server {
namespace {

constexpr double kIterationS = 0.010;

int64_t Micros(double seconds) { return std::llround(seconds * 1e6); }

struct Arrival {
  int64_t at_us = 0;  // wall time of the fake clock
  StateStamp state;
};

StateStamp Awaited(int64_t seq, double time) { return {seq, time, true}; }
StateStamp Streamed(int64_t seq, double time) { return {seq, time, false}; }
// An estimator's state it does not trust yet (robot_state_t.trusted false).
StateStamp Untrusted(int64_t seq, double time, bool awaiting) {
  return {seq, time, awaiting, false};
}

class FakeHost : public PlanSchedule::Host {
 public:
  explicit FakeHost(PlanSchedule* schedule) : schedule_(schedule) {}

  void Arrive(double at, StateStamp state) { arrivals_.push_back({Micros(at), state}); }

  void Handle(double seconds) override {
    if (!Deliver() && seconds > 0) {
      const int64_t until = now_us_ + std::max<int64_t>(1, Micros(seconds));
      now_us_ = arrivals_.empty() ? until : std::min(until, arrivals_.front().at_us);
      Deliver();
    }
  }
  bool StopRequested() override { return false; }
  double NowS() override { return static_cast<double>(now_us_) * 1e-6; }
  void TakePending() override { planned_ = pending_; }
  void RepeatPlanned() override {
    pending_ = planned_;
    trace.push_back("repeat " + std::to_string(planned_.seq));
  }
  void LoadPlanned(bool mid_iteration) override {
    trace.push_back((mid_iteration ? "fresh " : "load ") + std::to_string(planned_.seq));
  }
  void Iterate() override {
    now_us_ += Micros(kIterationS);
    trace.push_back("iterate");
  }
  void PrepareIteration() override {
    now_us_ += Micros(kIterationS / 2);
    trace.push_back("prepare");
  }
  void FinishIteration() override {
    now_us_ += Micros(kIterationS / 2);
    trace.push_back("finish");
  }
  void Publish(int iterations) override {
    trace.push_back("publish " + std::to_string(planned_.seq) + " x" + std::to_string(iterations));
  }
  void Withhold() override { trace.push_back("withhold " + std::to_string(planned_.seq)); }
  void ObserveDelay(double planned_time, double newest_time) override {
    delays.push_back({planned_time, newest_time});
  }
  void FreshStateTimedOut() override {
    ++timeouts;
    trace.push_back("timeout");
  }
  void Beat() override {}

  std::vector<std::string> trace;
  std::vector<Offered> offered;
  std::vector<std::pair<double, double>> delays;
  int timeouts = 0;

 private:
  // The arrivals due by now, through the schedule as the server's OnState passes them.
  bool Deliver() {
    bool any = false;
    while (!arrivals_.empty() && arrivals_.front().at_us <= now_us_) {
      const StateStamp s = arrivals_.front().state;
      arrivals_.pop_front();
      const Offered o = schedule_->Offer(s);
      offered.push_back(o);
      if (o == Offered::kTaken || o == Offered::kTakenSuperseding) pending_ = s;
      any = true;
    }
    return any;
  }

  PlanSchedule* schedule_;
  std::deque<Arrival> arrivals_;
  int64_t now_us_ = 0;
  StateStamp pending_, planned_;
};

using Trace = std::vector<std::string>;

void RunPasses(PlanSchedule* schedule, FakeHost* host, int passes) {
  for (int i = 0; i < passes; ++i) schedule->RunOnce(host);
}

TEST(PlanSchedule, LockstepAnswersExactlyEachAwaitedStateWithItsIterations) {
  PlanSchedule schedule({.mode = Mode::kLockstep, .iterations = 3});
  FakeHost host(&schedule);
  host.Arrive(0.0, Awaited(1, 0.00));
  host.Arrive(0.0, Streamed(2, 0.01));  // the sim awaits no plan for it
  host.Arrive(0.1, Awaited(3, 0.02));
  RunPasses(&schedule, &host, 6);
  EXPECT_EQ(host.trace, (Trace{"load 1", "iterate", "iterate", "iterate", "publish 1 x3", "load 3",
                               "iterate", "iterate", "iterate", "publish 3 x3"}));
  EXPECT_EQ(host.offered,
            (std::vector<Offered>{Offered::kTaken, Offered::kNotAwaited, Offered::kTaken}));
  EXPECT_FALSE(schedule.has_pending());  // nothing is planned again without a new awaited state
}

TEST(PlanSchedule, LockstepTakesTheNewestAwaitedStateAndSaysTheOlderOneIsSuperseded) {
  PlanSchedule schedule({.mode = Mode::kLockstep, .iterations = 1});
  FakeHost host(&schedule);
  host.Arrive(0.0, Awaited(4, 0.04));
  host.Arrive(0.0, Awaited(5, 0.05));  // arrived before the planner got to 4
  RunPasses(&schedule, &host, 2);
  EXPECT_EQ(host.trace, (Trace{"load 5", "iterate", "publish 5 x1"}));
  EXPECT_EQ(host.offered, (std::vector<Offered>{Offered::kTaken, Offered::kTakenSuperseding}));
}

TEST(PlanSchedule, StaleAndDuplicateStatesAreDroppedUntilAResetOrANewEpisode) {
  PlanSchedule schedule({.mode = Mode::kRealtime});
  EXPECT_EQ(schedule.Offer(Streamed(7, 0.014)), Offered::kTaken);
  EXPECT_EQ(schedule.Offer(Streamed(7, 0.014)), Offered::kDuplicate);
  EXPECT_EQ(schedule.Offer(Streamed(6, 0.012)), Offered::kStale);
  EXPECT_EQ(schedule.states_taken(), 1);
  schedule.ForgetNewest();  // an episode joined from the stream numbers its states anew
  EXPECT_EQ(schedule.Offer(Streamed(1, 0.002)), Offered::kTaken);
  EXPECT_TRUE(schedule.has_pending());
  schedule.Reset();
  EXPECT_FALSE(schedule.has_pending());
  EXPECT_EQ(schedule.Offer(Streamed(1, 0.002)), Offered::kTaken);
  // Lockstep drops them too, awaited or not.
  PlanSchedule lockstep({.mode = Mode::kLockstep});
  EXPECT_EQ(lockstep.Offer(Awaited(3, 0.03)), Offered::kTaken);
  EXPECT_EQ(lockstep.Offer(Awaited(3, 0.03)), Offered::kDuplicate);  // the sim re-sent it
  EXPECT_EQ(lockstep.Offer(Awaited(2, 0.02)), Offered::kStale);
}

TEST(PlanSchedule, RealtimeRefinesTheNewestStateAndReplansTheLastWhenNothingNewArrives) {
  PlanSchedule schedule({.mode = Mode::kRealtime, .iterations = 5});  // iterations: lockstep's
  FakeHost host(&schedule);
  host.Arrive(0.0, Streamed(1, 0.000));
  host.Arrive(0.0, Streamed(2, 0.002));    // both before the first pass: the newest is planned
  host.Arrive(0.025, Streamed(3, 0.004));  // during the third iteration
  RunPasses(&schedule, &host, 4);
  EXPECT_EQ(host.trace, (Trace{"load 2", "iterate", "publish 2 x1", "repeat 2",  //
                               "load 2", "iterate", "publish 2 x1", "repeat 2",  //
                               "load 2", "iterate", "publish 2 x1",              // 3 arrived
                               "load 3", "iterate", "publish 3 x1", "repeat 3"}));
  EXPECT_TRUE(host.delays.empty());  // measure_delay is off
}

TEST(PlanSchedule, RealtimeTellsHowFarTheSimMovedOnWhileAPlanWasMade) {
  PlanSchedule schedule({.mode = Mode::kRealtime, .measure_delay = true});
  FakeHost host(&schedule);
  host.Arrive(0.0, Streamed(1, 0.100));
  host.Arrive(0.004, Streamed(2, 0.104));
  host.Arrive(0.008, Streamed(3, 0.108));  // the newest when the plan went out
  RunPasses(&schedule, &host, 3);
  // Only the first plan saw a newer state arrive; the later ones, on 3 again, had nothing to tell.
  ASSERT_EQ(host.delays.size(), 1u);
  EXPECT_EQ(host.delays[0], std::make_pair(0.100, 0.108));
  EXPECT_EQ(host.trace, (Trace{"load 1", "iterate", "publish 1 x1",              //
                               "load 3", "iterate", "publish 3 x1", "repeat 3",  //
                               "load 3", "iterate", "publish 3 x1", "repeat 3"}));
}

TEST(PlanSchedule, SplitIterationTakesAFresherStateBetweenTheHalvesAndAnswersIt) {
  PlanSchedule schedule({.mode = Mode::kRealtime, .split_iteration = true});
  FakeHost host(&schedule);
  host.Arrive(0.0, Streamed(1, 0.000));
  host.Arrive(0.003, Streamed(2, 0.002));  // during the first half (0–5 ms)
  RunPasses(&schedule, &host, 2);
  EXPECT_EQ(host.trace, (Trace{"load 1", "prepare", "fresh 2", "finish", "publish 2 x1",
                               "repeat 2",  // nothing newer than 2
                               "load 2", "prepare", "finish", "publish 2 x1", "repeat 2"}));
}

TEST(PlanSchedule, SplitIterationIsRealtimeOnly) {
  PlanSchedule schedule({.mode = Mode::kLockstep, .iterations = 2, .split_iteration = true});
  FakeHost host(&schedule);
  host.Arrive(0.0, Awaited(1, 0.0));
  RunPasses(&schedule, &host, 1);
  EXPECT_EQ(host.trace, (Trace{"load 1", "iterate", "iterate", "publish 1 x2"}));
}

TEST(PlanSchedule, FreshStateWaitsForAStateNewerThanThePublishedPlan) {
  PlanSchedule schedule({.mode = Mode::kRealtime, .fresh_state = true});
  FakeHost host(&schedule);
  host.Arrive(0.0, Streamed(1, 0.000));
  host.Arrive(0.006, Streamed(2, 0.006));  // during the iteration: not fresh enough
  host.Arrive(0.014, Streamed(3, 0.014));  // 4 ms after the plan went out
  RunPasses(&schedule, &host, 2);
  EXPECT_EQ(host.trace, (Trace{"load 1", "iterate", "publish 1 x1", "load 3", "iterate",
                               "publish 3 x1", "timeout", "repeat 3"}));
  EXPECT_EQ(host.timeouts, 1);  // after 3 nothing came within the wait
  EXPECT_DOUBLE_EQ(host.NowS(), 0.024 + kFreshStateWaitS);
}

TEST(PlanSchedule, FreshStateTimesOutAndRefinesWhatItHasEveryTime) {
  PlanSchedule schedule({.mode = Mode::kRealtime, .fresh_state = true});
  FakeHost host(&schedule);
  host.Arrive(0.0, Streamed(1, 0.0));
  RunPasses(&schedule, &host, 3);
  EXPECT_EQ(host.timeouts, 3);
  EXPECT_EQ(host.trace, (Trace{"load 1", "iterate", "publish 1 x1", "timeout", "repeat 1", "load 1",
                               "iterate", "publish 1 x1", "timeout", "repeat 1", "load 1",
                               "iterate", "publish 1 x1", "timeout", "repeat 1"}));
  EXPECT_DOUBLE_EQ(host.NowS(), 3 * (kIterationS + kFreshStateWaitS));
}

TEST(PlanSchedule, FreshStateIsRealtimeOnly) {
  PlanSchedule schedule({.mode = Mode::kLockstep, .fresh_state = true});
  FakeHost host(&schedule);
  host.Arrive(0.0, Awaited(1, 0.0));
  RunPasses(&schedule, &host, 1);
  EXPECT_EQ(host.timeouts, 0);
  EXPECT_EQ(host.trace, (Trace{"load 1", "iterate", "publish 1 x1"}));
}

TEST(PlanSchedule, WaitsIdleWhenNoStateIsPending) {
  PlanSchedule schedule({.mode = Mode::kLockstep, .idle_wait_s = 0.05});
  FakeHost host(&schedule);
  RunPasses(&schedule, &host, 2);
  EXPECT_TRUE(host.trace.empty());
  EXPECT_DOUBLE_EQ(host.NowS(), 0.1);
}

TEST(PlanSchedule, LockstepPlansNothingFromAnUntrustedStateNorFromOneItSupersedes) {
  PlanSchedule schedule({.mode = Mode::kLockstep, .iterations = 1});
  FakeHost host(&schedule);
  host.Arrive(0.0, Awaited(1, 0.00));
  host.Arrive(0.1, Awaited(2, 0.01));
  host.Arrive(0.1, Untrusted(3, 0.02, true));   // before the planner took 2: 2 is not planned
  host.Arrive(0.2, Untrusted(4, 0.03, false));  // not awaited, and untrusted: still holding
  host.Arrive(0.3, Awaited(5, 0.04));
  RunPasses(&schedule, &host, 10);
  EXPECT_EQ(host.trace,
            (Trace{"load 1", "iterate", "publish 1 x1", "load 5", "iterate", "publish 5 x1"}));
  EXPECT_EQ(host.offered,
            (std::vector<Offered>{Offered::kTaken, Offered::kTaken, Offered::kUntrusted,
                                  Offered::kUntrusted, Offered::kTaken}));
  EXPECT_FALSE(schedule.holding());  // a trusted state ended the hold
  // So does one the sim awaits no plan for, if newer than the untrusted one.
  EXPECT_EQ(schedule.Offer(Untrusted(7, 0.06, false)), Offered::kUntrusted);
  EXPECT_EQ(schedule.Offer(Streamed(6, 0.05)), Offered::kNotAwaited);
  EXPECT_TRUE(schedule.holding());
  EXPECT_EQ(schedule.Offer(Streamed(8, 0.07)), Offered::kNotAwaited);
  EXPECT_FALSE(schedule.holding());
}

TEST(PlanSchedule, RealtimeStopsRefiningOnAnUntrustedStateUntilATrustedOneArrives) {
  PlanSchedule schedule({.mode = Mode::kRealtime});
  FakeHost host(&schedule);
  host.Arrive(0.0, Streamed(1, 0.000));
  host.Arrive(0.015, Untrusted(2, 0.002, false));  // during the second iteration
  host.Arrive(0.2, Streamed(3, 0.004));
  RunPasses(&schedule, &host, 4);
  EXPECT_TRUE(schedule.holding());
  RunPasses(&schedule, &host, 2);
  EXPECT_EQ(host.trace, (Trace{"load 1", "iterate", "publish 1 x1", "repeat 1",  //
                               "load 1", "iterate", "publish 1 x1",              // 2 arrived
                               "load 3", "iterate", "publish 3 x1", "repeat 3"}));
  EXPECT_FALSE(schedule.holding());
  // Stale untrusted states change nothing; a reset forgets the hold.
  EXPECT_EQ(schedule.Offer(Untrusted(2, 0.002, false)), Offered::kStale);
  EXPECT_EQ(schedule.Offer(Untrusted(4, 0.006, false)), Offered::kUntrusted);
  EXPECT_FALSE(schedule.has_pending());
  schedule.Reset();
  EXPECT_FALSE(schedule.holding());
}

TEST(PlanSchedule, APlanMadeWhileAnUntrustedStateArrivedIsWithheld) {
  PlanSchedule schedule({.mode = Mode::kRealtime, .split_iteration = true});
  FakeHost host(&schedule);
  host.Arrive(0.0, Streamed(1, 0.000));
  host.Arrive(0.003, Untrusted(2, 0.002, false));  // during the first half
  RunPasses(&schedule, &host, 2);
  EXPECT_EQ(host.trace, (Trace{"load 1", "prepare", "finish", "withhold 1"}));
}

TEST(PlanSchedule, RefusesWhatItCannotRun) {
  EXPECT_THROW(PlanSchedule({.iterations = 0}), std::invalid_argument);
  EXPECT_THROW(PlanSchedule({.fresh_state_wait_s = -1}), std::invalid_argument);
  EXPECT_EQ(ParseMode("realtime"), Mode::kRealtime);
  EXPECT_THROW(ParseMode("fast"), std::invalid_argument);
}

}  // namespace
}  // namespace hbmpc::mpc_server
