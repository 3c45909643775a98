#pragma once
// Graceful degradation of a realtime planner whose plans come too slowly (other work on the same
// cores, a throttled CPU): rather than publish every plan late — the sim meanwhile runs the last
// one ever further past its feedback knots — the planner does less per iteration and so answers
// sooner. The policy sees each plan's wall time (the state taken → its plan published) against a
// budget and sets an effort, the fraction of a full iteration's optional work the planner does
// (Planner::SetEffort: predictive sampling rolls out fewer candidates, iLQG's line search tries
// fewer step sizes; what every iteration needs — the nominal rollout, iLQG's derivatives and
// backward pass — stays):
//   - `patience` plans in a row over budget_ms: one level down (less effort), to the last level;
//   - `recover_patience` plans in a row with room for the level above — the plan's time with its
//     part that scales with effort (the host's measure: the rollouts; by default the whole plan,
//     an upper bound) scaled up by that level's effort over this one's, under headroom ×
//     budget_ms: one level up.
// A plan over budget breaks a run of plans with room and the other way round, so the effort
// moves only on a sustained change, and stepping up never lands straight back over budget when
// the scaling holds. Realtime only, opt-in (mpc_server --plan-budget-ms, the scenario's
// plan_budget_ms): the time a plan may take is the scenario's to say (realtime Stand and Push
// iterate in ≈ 9 ms, Walk in 25 ms), and off it changes nothing. The clock is the caller's, so
// tests drive it by hand.

#include <cstdint>
#include <vector>

namespace hbmpc::mpc_server {

struct DegradationSettings {
  double budget_ms = 0;  // > 0
  int patience = 3;
  int recover_patience = 20;
  double headroom = 0.9;                          // in (0, 1]
  std::vector<double> levels = {1.0, 0.75, 0.5};  // effort per level: 1 first, decreasing, > 0
};

class DegradationPolicy {
 public:
  // Throws std::invalid_argument naming the first bad setting.
  explicit DegradationPolicy(DegradationSettings settings);

  void PlanStarted(double now_s);
  // The plan made since PlanStarted went out; true when the effort changed (for the next plan).
  // scalable_ms: the part of its time that scales with the effort (< 0: all of it).
  bool PlanPublished(double now_s, double scalable_ms = -1);

  double effort() const { return settings_.levels[level_]; }
  int level() const { return level_; }
  double last_plan_ms() const { return last_plan_ms_; }
  // Plans published at each level (the effort they were made with).
  const std::vector<int64_t>& plans_per_level() const { return plans_per_level_; }
  int64_t steps_down() const { return steps_down_; }
  int64_t steps_up() const { return steps_up_; }
  const DegradationSettings& settings() const { return settings_; }

 private:
  DegradationSettings settings_;
  int level_ = 0;
  double started_s_ = 0;
  bool started_ = false;
  double last_plan_ms_ = 0;
  int over_ = 0, room_ = 0;  // plans in a row over budget, with room for the level above
  std::vector<int64_t> plans_per_level_;
  int64_t steps_down_ = 0, steps_up_ = 0;
};

}  // namespace hbmpc::mpc_server
