#pragma once
// The local model iLQG builds at one knot of the nominal trajectory: the linearised dynamics and
// sensors from mjd_transitionFD and the Gauss–Newton stage-cost derivatives (already scaled by
// 1/T).

#include <Eigen/Core>

namespace hbmpc::mpc_server::ilqg {

using RowMajorMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

struct KnotModel {
  // Row-major, as mjd_transitionFD writes them: dx' = A dx + B du, ds = sensor_x dx + sensor_u du.
  RowMajorMatrix A, B;                // ndx × ndx, ndx × nu
  RowMajorMatrix sensor_x, sensor_u;  // nsensordata × ndx, nsensordata × nu
  double cost = 0;                    // scaled stage cost
  Eigen::VectorXd cost_x, cost_u;     // ndx, nu
  Eigen::MatrixXd cost_xx, cost_uu;   // ndx × ndx, nu × nu
  Eigen::MatrixXd cost_ux;            // nu × ndx

  void Resize(int ndx, int nu, int nsensordata) {
    A.setZero(ndx, ndx);
    B.setZero(ndx, nu);
    sensor_x.setZero(nsensordata, ndx);
    sensor_u.setZero(nsensordata, nu);
    cost_x.setZero(ndx);
    cost_u.setZero(nu);
    cost_xx.setZero(ndx, ndx);
    cost_uu.setZero(nu, nu);
    cost_ux.setZero(nu, ndx);
  }
};

}  // namespace hbmpc::mpc_server::ilqg
