#pragma once
// What one rollout recorded, knot by knot, in storage sized once for a model, residual dimension
// and knot count, so that a planner can roll out into the same Trajectory every iteration without
// allocating.

#include <mujoco/mujoco.h>

#include <vector>

namespace hbmpc::mpc_server::rollout {

class Trajectory {
 public:
  Trajectory() = default;
  Trajectory(const mjModel* m, int residual_dim, int steps) { Resize(m, residual_dim, steps); }

  // Sizes the storage for `steps` knots (≥ 1) of model m with residual_dim residual entries.
  // Allocates only when a size grows; throws std::invalid_argument for steps < 1 or
  // residual_dim < 0.
  void Resize(const mjModel* m, int residual_dim, int steps);

  int steps() const { return steps_; }
  int nq() const { return nq_; }
  int nv() const { return nv_; }
  int na() const { return na_; }
  int nu() const { return nu_; }
  int nsensordata() const { return nsensordata_; }
  int residual_dim() const { return residual_dim_; }

  // Knot t ∈ [0, steps): sim time of x_t, the state x_t, the controls u_t applied from it, the
  // sensordata computed at (x_t, u_t), the residual r(x_t, u_t) and the stage cost.
  double time(int t) const { return times_[t]; }
  const double* qpos(int t) const { return qpos_.data() + t * nq_; }
  const double* qvel(int t) const { return qvel_.data() + t * nv_; }
  const double* act(int t) const { return act_.data() + t * na_; }
  const double* ctrl(int t) const { return ctrl_.data() + t * nu_; }
  const double* sensordata(int t) const { return sensordata_.data() + t * nsensordata_; }
  const double* residual(int t) const { return residual_.data() + t * residual_dim_; }
  double cost(int t) const { return costs_[t]; }

  // Mean stage cost over the knots; +inf when the rollout diverged.
  double total_return() const { return total_return_; }
  // A non-finite number or a MuJoCo warning appeared; knots from diverged_at() on are not valid.
  bool diverged() const { return diverged_at_ >= 0; }
  int diverged_at() const { return diverged_at_; }  // -1: did not diverge

  // Writers, for Rollout (rollout.h) and planners that fill a trajectory themselves.
  double* mutable_times() { return times_.data(); }
  double* mutable_qpos(int t) { return qpos_.data() + t * nq_; }
  double* mutable_qvel(int t) { return qvel_.data() + t * nv_; }
  double* mutable_act(int t) { return act_.data() + t * na_; }
  double* mutable_ctrl(int t) { return ctrl_.data() + t * nu_; }
  double* mutable_sensordata(int t) { return sensordata_.data() + t * nsensordata_; }
  double* mutable_residual(int t) { return residual_.data() + t * residual_dim_; }
  double* mutable_costs() { return costs_.data(); }
  void set_total_return(double total_return) { total_return_ = total_return; }
  void set_diverged_at(int t) { diverged_at_ = t; }

 private:
  int steps_ = 0;
  int nq_ = 0, nv_ = 0, na_ = 0, nu_ = 0, nsensordata_ = 0, residual_dim_ = 0;
  std::vector<double> times_, qpos_, qvel_, act_, ctrl_, sensordata_, residual_, costs_;
  double total_return_ = 0;
  int diverged_at_ = -1;
};

}  // namespace hbmpc::mpc_server::rollout
