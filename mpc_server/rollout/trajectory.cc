#include "mpc_server/rollout/trajectory.h"

#include <stdexcept>
#include <string>

namespace hbmpc::mpc_server::rollout {

void Trajectory::Resize(const mjModel* m, int residual_dim, int steps) {
  if (steps < 1) {
    throw std::invalid_argument("a trajectory needs at least one knot (got " +
                                std::to_string(steps) + ")");
  }
  if (residual_dim < 0) {
    throw std::invalid_argument("residual_dim must be >= 0 (got " + std::to_string(residual_dim) +
                                ")");
  }
  steps_ = steps;
  nq_ = m->nq;
  nv_ = m->nv;
  na_ = m->na;
  nu_ = m->nu;
  nsensordata_ = m->nsensordata;
  residual_dim_ = residual_dim;
  // resize() keeps the capacity when shrinking, so alternating sizes allocate at most once.
  times_.resize(steps);
  qpos_.resize(steps * nq_);
  qvel_.resize(steps * nv_);
  act_.resize(steps * na_);
  ctrl_.resize(steps * nu_);
  sensordata_.resize(steps * nsensordata_);
  residual_.resize(steps * residual_dim_);
  costs_.resize(steps);
  total_return_ = 0;
  diverged_at_ = -1;
}

}  // namespace hbmpc::mpc_server::rollout
