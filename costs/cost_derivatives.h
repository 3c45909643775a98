#pragma once
// Residual Jacobians and Gauss–Newton stage-cost derivatives at one knot, for iLQG.
//
// The residual's Jacobians follow by the chain rule (see cost.h):
//   r_x = ∂r/∂s · ds/dx + ∂r/∂x|explicit,   r_u = ∂r/∂s · ds/du + ∂r/∂u|explicit,
// where ds/dx and ds/du come from mjd_transitionFD and the partials of Cost::Residual are taken by
// central differences without physics: in sensor space, in the tangent space of qpos (perturbed
// with mj_integratePos, as mjd_transitionFD perturbs it), and in qvel, act and ctrl. States use the
// tangent layout dx = [dqpos (nv), dqvel (nv), dact (na)], ndx = 2·nv + na.
//
// The stage derivatives are Gauss–Newton (the residual's second derivatives are dropped), with
// every weight multiplied by `scale` (1/T when the return is the mean over T steps):
//   c    = scale Σ_k w_k n_k(r_k)
//   c_x  = scale Σ_k w_k r_k,xᵀ ∇n_k          c_u  = scale Σ_k w_k r_k,uᵀ ∇n_k
//   c_xx = scale Σ_k w_k r_k,xᵀ ∇²n_k r_k,x   c_uu = scale Σ_k w_k r_k,uᵀ ∇²n_k r_k,u
//   c_ux = scale Σ_k w_k r_k,uᵀ ∇²n_k r_k,x
// Separable norms use their diagonal Hessian.
//
// Thread-safety: one CostDerivatives per thread; the Cost is only read through const members.
// Nothing allocates after construction.

#include <mujoco/mujoco.h>

#include <Eigen/Core>

#include "costs/cost.h"

namespace hbmpc::costs {

class CostDerivatives {
 public:
  using RowMajorMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

  // Sizes the scratch for the model and the cost's residual_dim() and terms; both must outlive
  // this object. Central-difference step for the residual partials: `eps`.
  CostDerivatives(const mjModel* m, const Cost* cost, double eps = 1e-6);

  // r, r_x and r_u at one knot. ds_dx: nsensordata × ndx, ds_du: nsensordata × nu, both row-major
  // (the 7th and 8th outputs of mjd_transitionFD); may be null when nsensordata is 0.
  void ComputeResidualJacobians(const ResidualInputs& in, const double* ds_dx, const double* ds_du);

  // Gauss–Newton stage derivatives from the last ComputeResidualJacobians, using the cost's
  // current weights and norms.
  void ComputeStageDerivatives(double scale);

  const Eigen::VectorXd& residual() const { return residual_; }
  const Eigen::MatrixXd& residual_x() const { return residual_x_; }  // residual_dim × ndx
  const Eigen::MatrixXd& residual_u() const { return residual_u_; }  // residual_dim × nu
  // ∂r/∂s (residual_dim × nsensordata) of the last call; columns of sensors whose rows of ds/dx
  // and ds/du are all zero are not computed (left zero): they cannot enter the chain rule.
  const Eigen::MatrixXd& residual_s() const { return residual_s_; }

  double value() const { return value_; }
  const Eigen::VectorXd& cost_x() const { return cost_x_; }    // ndx
  const Eigen::VectorXd& cost_u() const { return cost_u_; }    // nu
  const Eigen::MatrixXd& cost_xx() const { return cost_xx_; }  // ndx × ndx
  const Eigen::MatrixXd& cost_uu() const { return cost_uu_; }  // nu × nu
  const Eigen::MatrixXd& cost_ux() const { return cost_ux_; }  // nu × ndx

 private:
  // (r(+eps) − r(−eps)) / (2 eps) into column `column` of `out`, with the inputs perturbed by
  // `perturb(sign · eps)` and restored by `perturb(0)` (perturb writes into the scratch copies).
  template <typename Perturb>
  void CentralDifference(Perturb&& perturb, Eigen::Ref<Eigen::MatrixXd> out, Eigen::Index column);

  const mjModel* model_;
  const Cost* cost_;
  double eps_;
  int nq_, nv_, na_, nu_, ns_, ndx_, nr_;

  // Perturbed copies of the inputs and the residuals around them.
  ResidualInputs perturbed_;
  Eigen::VectorXd sensordata_, qpos_, qvel_, act_, ctrl_;
  Eigen::VectorXd tangent_;  // nv, a unit direction for mj_integratePos
  Eigen::VectorXd residual_plus_, residual_minus_;
  Eigen::MatrixXd partial_column_;  // residual_dim × 1, one explicit partial

  Eigen::VectorXd residual_;
  Eigen::MatrixXd residual_s_, residual_x_, residual_u_;

  // Stage-derivative scratch: the weighted gradient of the norms (residual_dim), the weighted
  // Hessian times r_x and r_u, and the Hessians of dense norms (largest term dim squared).
  Eigen::VectorXd weighted_gradient_, hessian_diagonal_;
  Eigen::MatrixXd weighted_hessian_x_, weighted_hessian_u_, dense_hessian_;

  double value_ = 0.0;
  Eigen::VectorXd cost_x_, cost_u_;
  Eigen::MatrixXd cost_xx_, cost_uu_, cost_ux_;
};

}  // namespace hbmpc::costs
