#pragma once
// iLQG's backward pass (Riccati recursion) with control limits handled by the box QP at each knot
// (Tassa, Mansard, Todorov 2014). For knots t = T−2 … 0, with V at T−1 from the last knot's cost:
//   Q_x = c_x + Aᵀ V_x,  Q_u = c_u + Bᵀ V_x,  Q_xx = c_xx + Aᵀ V_xx A,
//   Q_uu = c_uu + Bᵀ V_xx B,  Q_ux = c_ux + Bᵀ V_xx A,
//   du = argmin ½ duᵀ (Q_uu + μI) du + Q_uᵀ du  s.t. lower_t ≤ du ≤ upper_t,
//   K = −(Q_uu + μI)_ff⁻¹ Q_ux on the free rows, 0 on the clamped rows,
//   V_x = Q_x + Kᵀ Q_uu du + Kᵀ Q_u + Q_uxᵀ du,  V_xx = Q_xx + Kᵀ Q_uu K + Kᵀ Q_ux + Q_uxᵀ K.
// The last knot's dependence on the held control u_{T−1} = u_{T−2} is ignored (it is a terminal
// cost in x only). The expected change of the return for a step α is α·dV1 + α²·dV2.

#include <Eigen/Core>
#include <vector>

#include "mpc_server/ilqg/box_qp.h"
#include "mpc_server/ilqg/knot_model.h"

namespace hbmpc::mpc_server::ilqg {

class BackwardPass {
 public:
  BackwardPass() : qp_(0) {}

  // Sizes everything for `steps` knots; allocates only when a size changes.
  void Resize(int steps, int ndx, int nu, const BoxQpOptions& options);

  // knots: steps models; lower/upper: (steps − 1) × nu bounds on du, row-major (±inf for rows
  // without limits). False when a knot's QP is not positive definite or a number is not finite
  // (raise μ and retry). Allocates nothing.
  bool Run(const std::vector<KnotModel>& knots, const double* lower, const double* upper,
           double regularization);

  // Results of the last successful Run, knots t < steps − 1.
  const Eigen::VectorXd& du(int t) const { return du_[t]; }
  const Eigen::MatrixXd& gains(int t) const { return gains_[t]; }  // nu × ndx
  bool clamped(int t, int row) const { return clamped_[t * nu_ + row] != 0; }
  double expected_linear() const { return dv1_; }
  double expected_quadratic() const { return dv2_; }

 private:
  int steps_ = 0, ndx_ = 0, nu_ = 0;
  BoxQp qp_;
  std::vector<Eigen::VectorXd> du_;
  std::vector<Eigen::MatrixXd> gains_;
  std::vector<unsigned char> clamped_;
  double dv1_ = 0, dv2_ = 0;

  Eigen::VectorXd value_x_, q_x_, q_u_, lower_, upper_, work_u_;
  Eigen::MatrixXd value_xx_, q_xx_, q_uu_, q_uu_regularized_, q_ux_;
  Eigen::MatrixXd vxx_a_, vxx_b_, free_rhs_, work_xx_;
};

}  // namespace hbmpc::mpc_server::ilqg
