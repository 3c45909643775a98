#include "mpc_server/ilqg/backward_pass.h"

namespace hbmpc::mpc_server::ilqg {

void BackwardPass::Resize(int steps, int ndx, int nu, const BoxQpOptions& options) {
  if (steps == steps_ && ndx == ndx_ && nu == nu_) return;
  steps_ = steps;
  ndx_ = ndx;
  nu_ = nu;
  qp_ = BoxQp(nu, options);
  du_.assign(steps, Eigen::VectorXd::Zero(nu));
  gains_.assign(steps, Eigen::MatrixXd::Zero(nu, ndx));
  clamped_.assign(static_cast<std::size_t>(steps) * nu, 0);
  value_x_.setZero(ndx);
  q_x_.setZero(ndx);
  q_u_.setZero(nu);
  lower_.setZero(nu);
  upper_.setZero(nu);
  work_u_.setZero(nu);
  value_xx_.setZero(ndx, ndx);
  q_xx_.setZero(ndx, ndx);
  q_uu_.setZero(nu, nu);
  q_uu_regularized_.setZero(nu, nu);
  q_ux_.setZero(nu, ndx);
  vxx_a_.setZero(ndx, ndx);
  vxx_b_.setZero(ndx, nu);
  free_rhs_.setZero(nu, ndx);
  work_xx_.setZero(ndx, ndx);
}

bool BackwardPass::Run(const std::vector<KnotModel>& knots, const double* lower,
                       const double* upper, double regularization) {
  const KnotModel& last = knots[steps_ - 1];
  value_x_ = last.cost_x;
  value_xx_ = last.cost_xx;
  dv1_ = 0;
  dv2_ = 0;
  for (int t = steps_ - 2; t >= 0; --t) {
    const KnotModel& k = knots[t];
    q_x_ = k.cost_x;
    q_x_.noalias() += k.A.transpose() * value_x_;
    q_u_ = k.cost_u;
    q_u_.noalias() += k.B.transpose() * value_x_;
    vxx_a_.noalias() = value_xx_ * k.A;
    vxx_b_.noalias() = value_xx_ * k.B;
    q_xx_ = k.cost_xx;
    q_xx_.noalias() += k.A.transpose() * vxx_a_;
    q_uu_ = k.cost_uu;
    q_uu_.noalias() += k.B.transpose() * vxx_b_;
    q_ux_ = k.cost_ux;
    q_ux_.noalias() += k.B.transpose() * vxx_a_;

    // Rounding makes the products slightly asymmetric; the QP and the factor want symmetry.
    q_uu_regularized_ = 0.5 * (q_uu_ + q_uu_.transpose());
    q_uu_regularized_.diagonal().array() += regularization;
    if (!q_uu_regularized_.allFinite() || !q_u_.allFinite() || !q_ux_.allFinite()) return false;

    for (int i = 0; i < nu_; ++i) {
      lower_[i] = lower[t * nu_ + i];
      upper_[i] = upper[t * nu_ + i];
    }
    Eigen::VectorXd& du = du_[t];
    du.setZero();
    const BoxQpStatus status = qp_.Solve(q_uu_regularized_, q_u_, lower_, upper_, du);
    if (status == BoxQpStatus::kNotPositiveDefinite) return false;

    Eigen::MatrixXd& gains = gains_[t];
    gains.setZero();
    const int num_free = qp_.num_free();
    const auto free_rows = qp_.free_rows();
    auto rhs = free_rhs_.topRows(num_free);
    for (int f = 0; f < num_free; ++f) rhs.row(f) = q_ux_.row(free_rows[f]);
    qp_.SolveFree(rhs);
    for (int f = 0; f < num_free; ++f) gains.row(free_rows[f]) = -rhs.row(f);
    for (int i = 0; i < nu_; ++i) clamped_[t * nu_ + i] = qp_.IsClamped(i) ? 1 : 0;

    // V_x = Q_x + Kᵀ Q_uu du + Kᵀ Q_u + Q_uxᵀ du.
    work_u_.noalias() = q_uu_ * du;
    work_u_ += q_u_;
    value_x_ = q_x_;
    value_x_.noalias() += gains.transpose() * work_u_;
    value_x_.noalias() += q_ux_.transpose() * du;
    // V_xx = Q_xx + Kᵀ Q_uu K + Kᵀ Q_ux + Q_uxᵀ K, symmetrised.
    free_rhs_.noalias() = q_uu_ * gains;
    free_rhs_ += q_ux_;
    work_xx_ = q_xx_;
    work_xx_.noalias() += gains.transpose() * free_rhs_;
    work_xx_.noalias() += q_ux_.transpose() * gains;
    value_xx_ = 0.5 * (work_xx_ + work_xx_.transpose());

    dv1_ += du.dot(q_u_);
    work_u_.noalias() = q_uu_ * du;
    dv2_ += 0.5 * du.dot(work_u_);
    if (!value_x_.allFinite() || !value_xx_.allFinite()) return false;
  }
  return true;
}

}  // namespace hbmpc::mpc_server::ilqg
