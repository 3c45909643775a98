#include "mpc_server/plan_schedule.h"

#include <stdexcept>
#include <utility>

namespace hbmpc::mpc_server {

Mode ParseMode(const std::string& name) {
  if (name == "lockstep") return Mode::kLockstep;
  if (name == "realtime") return Mode::kRealtime;
  throw std::invalid_argument("mode '" + name + "' is not one of lockstep, realtime");
}

PlanSchedule::PlanSchedule(ScheduleConfig config) : config_(std::move(config)) {
  if (config_.iterations < 1) throw std::invalid_argument("iterations must be >= 1");
  if (!(config_.fresh_state_wait_s >= 0) || !(config_.idle_wait_s >= 0)) {
    throw std::invalid_argument("the schedule's waits must be >= 0 s");
  }
}

Offered PlanSchedule::Offer(const StateStamp& state) {
  const bool lockstep = config_.mode == Mode::kLockstep;
  // An untrusted state holds the planner whether or not the sim awaits a plan for it; a newer
  // trusted one ends the hold, awaited or not.
  if (lockstep && !state.awaiting_plan && state.trusted) {
    if (state.seq > newest_seq_) holding_ = false;
    return Offered::kNotAwaited;
  }
  // Against the newest state taken, not the last one planned: the realtime planner takes states
  // mid-iteration, and a state overtaken on the bus must not replace a newer one.
  if (state.seq <= newest_seq_) {
    // The same seq: a repeat (or the lockstep sim re-sending the state it awaits an answer to).
    return state.seq == newest_seq_ ? Offered::kDuplicate : Offered::kStale;
  }
  newest_seq_ = state.seq;
  if (!state.trusted) {
    has_pending_ = false;  // nor is an older pending state planned: this one says it is untrue
    holding_ = true;
    return Offered::kUntrusted;
  }
  holding_ = false;
  const bool superseding = lockstep && has_pending_;  // the sim moved on without this answer
  pending_ = state;
  has_pending_ = true;
  ++states_taken_;
  return superseding ? Offered::kTakenSuperseding : Offered::kTaken;
}

void PlanSchedule::ForgetNewest() { newest_seq_ = -1; }

void PlanSchedule::Reset() {
  newest_seq_ = -1;
  has_pending_ = false;
  holding_ = false;
}

bool PlanSchedule::TakePending(Host* host) {
  if (!has_pending_) return false;
  std::swap(planned_, pending_);
  has_pending_ = false;
  host->TakePending();
  return true;
}

void PlanSchedule::PlanAndPublish(Host* host, int iterations) {
  host->LoadPlanned(/*mid_iteration=*/false);
  for (int i = 0; i < iterations; ++i) {
    if (config_.mode == Mode::kRealtime && config_.split_iteration) {
      // Real-time iteration: the second half starts from whatever state arrived during the first.
      host->PrepareIteration();
      host->Handle(0.0);
      if (TakePending(host)) host->LoadPlanned(/*mid_iteration=*/true);
      host->FinishIteration();
    } else {
      host->Iterate();
    }
  }
  if (holding_) {
    host->Withhold();
    return;
  }
  host->Publish(iterations);
}

void PlanSchedule::WaitForNextState(Host* host) {
  const int64_t taken = states_taken_;
  const double deadline = host->NowS() + config_.fresh_state_wait_s;
  while (states_taken_ == taken && !host->StopRequested()) {
    const double left = deadline - host->NowS();
    if (left <= 0) {
      host->FreshStateTimedOut();
      return;
    }
    host->Handle(left);
  }
}

void PlanSchedule::RunOnce(Host* host) {
  host->Handle(has_pending_ ? 0.0 : config_.idle_wait_s);
  if (TakePending(host)) {
    const bool realtime = config_.mode == Mode::kRealtime;
    PlanAndPublish(host, realtime ? 1 : config_.iterations);
    if (realtime) {
      // How far the sim moved on while this plan was made: the freshest state now.
      host->Handle(0.0);
      if (config_.measure_delay && has_pending_) host->ObserveDelay(planned_.time, pending_.time);
      if (config_.fresh_state) WaitForNextState(host);
      if (!has_pending_ && !holding_) {  // keep refining until a newer one
        host->RepeatPlanned();
        pending_ = planned_;
        has_pending_ = true;
      }
    }
  }
  host->Beat();
}

void PlanSchedule::Run(Host* host) {
  while (!host->StopRequested()) RunOnce(host);
}

}  // namespace hbmpc::mpc_server
