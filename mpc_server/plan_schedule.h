#pragma once
// When mpc_server iterates, on which state, and when it publishes — the planner loop's schedule,
// apart from the bus, the planner and the state messages, so that tests drive it with hand-made
// state sequences and a clock of their own:
//   lockstep — exactly `iterations` iterations for every state that awaits a plan, then the plan
//              answering that state; states that await none are not planned for;
//   realtime — one iteration at a time on the newest state, publishing after each; when nothing
//              newer has arrived, the state last planned is refined again. With split_iteration
//              the second half of an iteration starts from a state that arrived during the first
//              (and the plan answers that one); with fresh_state the next iteration waits, at most
//              fresh_state_wait_s, for a state that arrived after the plan went out.
// A state no newer (seq) than the newest one taken is dropped, in either mode: a repeat, or one
// overtaken on the bus, must not replace a newer one pending or being planned.
// An untrusted state (an estimator initialising or lost: robot_state_t.trusted false) holds the
// schedule: the pending state is dropped, nothing is published (a plan being made when it arrived
// is withheld) and, in realtime, nothing is refined, until a trusted state newer than it arrives.
// The sim's fallback holds the robot meanwhile (in lockstep only after sim_server's
// --plan-timeout; without one the sim waits for a plan as it always does).
//
// The schedule holds only the states' stamps; the host (MpcServer) keeps the states themselves in
// two slots, pending and planned, that it swaps and copies when told, so that nothing is allocated.

#include <cstdint>
#include <string>

namespace hbmpc::mpc_server {

enum class Mode { kLockstep, kRealtime };
// "lockstep" | "realtime"; throws std::invalid_argument naming the allowed values.
Mode ParseMode(const std::string& name);

// fresh_state's longest wait for the next state: ten 2 ms physics steps, so that a sim running at
// a quarter of real time (a state every 8 ms of wall time) still answers within it.
constexpr double kFreshStateWaitS = 0.02;

struct ScheduleConfig {
  Mode mode = Mode::kLockstep;
  int iterations = 1;  // lockstep: iterations per awaited state (≥ 1)
  // Realtime only (ignored in lockstep), see above.
  bool split_iteration = false;
  bool fresh_state = false;
  // Realtime: after each plan, tell the host how far the sim moved on while it was made
  // (Host::ObserveDelay), for the latency compensator.
  bool measure_delay = false;
  double fresh_state_wait_s = kFreshStateWaitS;
  // How long one pass waits for a state when none is pending, so that heartbeats keep going.
  double idle_wait_s = 0.05;
};

// What the schedule reads of a state.
struct StateStamp {
  int64_t seq = -1;
  double time = 0;  // sim time (s)
  bool awaiting_plan = false;
  bool trusted = true;
};

// What became of a state offered to the schedule.
enum class Offered {
  kTaken,             // now the pending state
  kTakenSuperseding,  // lockstep: taken, and the pending one will never be answered
  kNotAwaited,        // lockstep: the sim awaits no plan for it
  kDuplicate,         // the newest seq taken, again
  kStale,             // older than the newest taken
  kUntrusted,         // newest, but not to be planned from: the schedule holds (see above)
};

class PlanSchedule {
 public:
  // What the schedule drives. Handle delivers states through PlanSchedule::Offer; the host copies
  // a state into its pending slot when Offer takes it.
  class Host {
   public:
    virtual ~Host() = default;
    // Handles the events that arrive within `seconds` (0: only those already waiting).
    virtual void Handle(double seconds) = 0;
    virtual bool StopRequested() = 0;
    virtual double NowS() = 0;  // a steady clock, seconds
    // The pending state becomes the planned one (a swap of the slots).
    virtual void TakePending() = 0;
    // The planned state is pending again, to be refined once more (a copy).
    virtual void RepeatPlanned() = 0;
    // Loads the planned state into the planner: to start a plan, or (mid_iteration) between an
    // iteration's halves.
    virtual void LoadPlanned(bool mid_iteration) = 0;
    virtual void Iterate() = 0;
    virtual void PrepareIteration() = 0;
    virtual void FinishIteration() = 0;
    // Publishes the plan answering the planned state, made with `iterations` iterations.
    virtual void Publish(int iterations) = 0;
    // The plan made for the planned state is not published: an untrusted state arrived meanwhile.
    virtual void Withhold() {}
    // The sim time of the state planned and of the newest one that arrived meanwhile.
    virtual void ObserveDelay(double planned_time, double newest_time) = 0;
    virtual void FreshStateTimedOut() = 0;
    virtual void Beat() = 0;
  };

  // Throws std::invalid_argument for iterations < 1 or a negative wait.
  explicit PlanSchedule(ScheduleConfig config);

  Offered Offer(const StateStamp& state);
  // A new episode joined from the state stream: its seq numbers start again.
  void ForgetNewest();
  // A RESET: forgets the newest seq and the pending state.
  void Reset();

  // One pass of the loop: wait for or handle events, plan if a state is pending, beat.
  void RunOnce(Host* host);
  // Passes until the host asks to stop.
  void Run(Host* host);

  const ScheduleConfig& config() const { return config_; }
  bool has_pending() const { return has_pending_; }
  // Whether the newest state was untrusted: nothing is planned or published until a trusted one.
  bool holding() const { return holding_; }
  int64_t states_taken() const { return states_taken_; }

 private:
  bool TakePending(Host* host);
  void PlanAndPublish(Host* host, int iterations);
  void WaitForNextState(Host* host);

  ScheduleConfig config_;
  bool has_pending_ = false;
  bool holding_ = false;
  StateStamp pending_, planned_;
  int64_t newest_seq_ = -1;   // the newest state taken this episode
  int64_t states_taken_ = 0;  // over all episodes
};

}  // namespace hbmpc::mpc_server
