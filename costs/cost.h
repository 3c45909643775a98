#pragma once
// A task's stage cost as the planners see it: c(x, u) = Σ_k w_k · n_k(r_k(x, u)), with residual
// terms r_k, norms n_k and weights w_k (no division by a term's dimension). The trajectory return
// is the mean stage cost over the horizon's steps.
//
// Residuals are functions of what a physics step exposes about (x_t, u_t): the sensordata computed
// by mj_step at x_t (before integration), the state x_t itself (qpos, qvel, act) and the controls
// u_t. Because sensordata enters only through its values, the residual Jacobians follow by the
// chain rule from the sensor derivatives mjd_transitionFD already computes:
//   dr/dx = ∂r/∂s · ds/dx + ∂r/∂x|explicit,   dr/du = ∂r/∂s · ds/du + ∂r/∂u|explicit,
// with the partials of the cheap residual function taken by finite differences (no physics).
//
// Implementations: costs/ (the H1 tasks, shaped and hb variants); tests' own small systems.
// Thread-safety: every const member may be called from several threads at once.

#include <mujoco/mujoco.h>

#include <Eigen/Core>
#include <string>
#include <utility>
#include <vector>

#include "costs/norms.h"

namespace hbmpc::costs {

struct CostTerm {
  std::string name;  // configuration name, e.g. "posture"
  int dim = 0;
  Norm norm;
  double weight = 0;
};

// What a residual may read about one step. All pointers are the model's sizes.
struct ResidualInputs {
  const double* sensordata = nullptr;  // nsensordata, computed by the step at x_t
  const double* qpos = nullptr;        // nq, x_t
  const double* qvel = nullptr;        // nv
  const double* act = nullptr;         // na
  const double* ctrl = nullptr;        // nu, u_t
  double time = 0;                     // sim time of x_t (s)
};

// What a cost may read of the state a plan starts from, as received (before any latency
// prediction): the goals of some tasks follow it.
struct PlanningState {
  double time = 0;  // sim time (s)
  int nmocap = 0;
  const double* mocap_pos = nullptr;  // nmocap × 3, world frame (m), the model's mocap order
};

// An episode's goals as the task manager announces them (episode_command_t's RESET and
// SET_TARGET), its numbers checked finite by the receiver.
struct GoalAnnouncement {
  bool reset = false;         // a new episode: its goals are in force at once
  double walk_speed = 0;      // m/s; <= 0: no walk goal announced
  double walk_direction = 0;  // rad, counter-clockwise from world x
  // Otherwise the goals are in force for the states later than this sim time (s): the task
  // manager announces a change at a state, and a plan for that state is already on its way.
  double goal_time = 0;
};

class Cost {
 public:
  virtual ~Cost() = default;

  const std::vector<CostTerm>& terms() const { return terms_; }
  int residual_dim() const { return residual_dim_; }

  // Writes the residual_dim() residual entries, terms in order.
  virtual void Residual(const mjModel* m, const ResidualInputs& in, double* residual) const = 0;

  // Σ_k w_k n_k(r_k).
  double StageCost(const double* residual) const;

  // Sets a named parameter; names are "weight.<term>" (finite, ≥ 0) for every term, "<term>.p" for
  // terms whose norm reads p and "<term>.q" for those that also read q (values checked with
  // ValidateNorm; a quadratic term has neither), plus task goals an implementation declares (e.g.
  // "goal.speed"). Throws std::invalid_argument naming the parameter and listing ParameterNames().
  // Not thread-safe: call between planner iterations. Implementations with goals override it,
  // handle their own names and pass the rest to Cost::SetParameter.
  virtual void SetParameter(const std::string& name, double value);
  // Every name SetParameter accepts, terms in order. Implementations with goals override it and
  // append theirs to Cost::ParameterNames(), so that error messages list them too.
  virtual std::vector<std::string> ParameterNames() const;
  // The task goals now in force, names and values side by side (e.g. "goal.speed", 1.0); none by
  // default. Fills the vectors in place (the planner reports them with every plan).
  virtual void GoalValues(std::vector<std::string>* names, std::vector<double>* values) const {
    names->clear();
    values->clear();
  }
  // Task target (the Push goal, world frame, m). Default: the cost has no target (throws).
  virtual void SetTarget(const double target[3]);

  // The episode's goals, as announced; a cost whose task has none of them ignores them (the
  // default). Not thread-safe, as SetParameter; may throw std::invalid_argument as SetParameter.
  virtual void AnnounceGoals(const GoalAnnouncement& goals) { (void)goals; }
  // Called with each state before a plan starts from it, so that goals that follow the state (a
  // Walk goal falling due, the Push target on its marker) are in force for that plan; nothing by
  // default. Not thread-safe, as SetParameter. Must not allocate: it is on the planner's hot path.
  virtual void BeginPlanning(const PlanningState& state) { (void)state; }

 protected:
  // Implementations declare their terms once, in their constructor. Throws std::invalid_argument
  // for an empty or repeated name, dim ≤ 0, an invalid norm or a negative or non-finite weight.
  void SetTerms(std::vector<CostTerm> terms);

 private:
  std::vector<CostTerm> terms_;
  int residual_dim_ = 0;
};

}  // namespace hbmpc::costs
