#include "costs/cost_derivatives.h"

#include <algorithm>

namespace hbmpc::costs {
namespace {

using ConstRowMajorMap = Eigen::Map<const CostDerivatives::RowMajorMatrix>;

}  // namespace

CostDerivatives::CostDerivatives(const mjModel* m, const Cost* cost, double eps)
    : model_(m),
      cost_(cost),
      eps_(eps),
      nq_(m->nq),
      nv_(m->nv),
      na_(m->na),
      nu_(m->nu),
      ns_(m->nsensordata),
      ndx_(2 * m->nv + m->na),
      nr_(cost->residual_dim()) {
  sensordata_.setZero(ns_);
  qpos_.setZero(nq_);
  qvel_.setZero(nv_);
  act_.setZero(na_);
  ctrl_.setZero(nu_);
  tangent_.setZero(nv_);
  residual_plus_.setZero(nr_);
  residual_minus_.setZero(nr_);
  residual_.setZero(nr_);
  residual_s_.setZero(nr_, ns_);
  residual_x_.setZero(nr_, ndx_);
  residual_u_.setZero(nr_, nu_);
  partial_column_.setZero(nr_, 1);
  weighted_gradient_.setZero(nr_);
  hessian_diagonal_.setZero(nr_);
  weighted_hessian_x_.setZero(nr_, ndx_);
  weighted_hessian_u_.setZero(nr_, nu_);
  int max_dim = 0;
  for (const CostTerm& term : cost->terms()) max_dim = std::max(max_dim, term.dim);
  dense_hessian_.setZero(max_dim, max_dim);
  cost_x_.setZero(ndx_);
  cost_u_.setZero(nu_);
  cost_xx_.setZero(ndx_, ndx_);
  cost_uu_.setZero(nu_, nu_);
  cost_ux_.setZero(nu_, ndx_);
  perturbed_.sensordata = sensordata_.data();
  perturbed_.qpos = qpos_.data();
  perturbed_.qvel = qvel_.data();
  perturbed_.act = act_.data();
  perturbed_.ctrl = ctrl_.data();
}

template <typename Perturb>
void CostDerivatives::CentralDifference(Perturb&& perturb, Eigen::Ref<Eigen::MatrixXd> out,
                                        Eigen::Index column) {
  perturb(eps_);
  cost_->Residual(model_, perturbed_, residual_plus_.data());
  perturb(-eps_);
  cost_->Residual(model_, perturbed_, residual_minus_.data());
  perturb(0.0);
  out.col(column) = (residual_plus_ - residual_minus_) / (2.0 * eps_);
}

void CostDerivatives::ComputeResidualJacobians(const ResidualInputs& in, const double* ds_dx,
                                               const double* ds_du) {
  std::copy_n(in.sensordata, ns_, sensordata_.data());
  std::copy_n(in.qpos, nq_, qpos_.data());
  std::copy_n(in.qvel, nv_, qvel_.data());
  if (na_ > 0) std::copy_n(in.act, na_, act_.data());
  std::copy_n(in.ctrl, nu_, ctrl_.data());
  perturbed_.time = in.time;
  cost_->Residual(model_, in, residual_.data());

  residual_s_.setZero();
  if (ns_ > 0) {
    const ConstRowMajorMap sx(ds_dx, ns_, ndx_);
    const ConstRowMajorMap su(ds_du, ns_, nu_);
    for (int j = 0; j < ns_; ++j) {
      if (sx.row(j).isZero(0.0) && su.row(j).isZero(0.0)) continue;
      CentralDifference([&](double h) { sensordata_[j] = in.sensordata[j] + h; }, residual_s_, j);
    }
    residual_x_.noalias() = residual_s_ * sx;
    residual_u_.noalias() = residual_s_ * su;
  } else {
    residual_x_.setZero();
    residual_u_.setZero();
  }

  // Explicit partials, added to the chain-rule terms.
  for (int j = 0; j < nv_; ++j) {
    CentralDifference(
        [&](double h) {
          std::copy_n(in.qpos, nq_, qpos_.data());
          if (h != 0.0) {
            tangent_[j] = 1.0;
            mj_integratePos(model_, qpos_.data(), tangent_.data(), h);
            tangent_[j] = 0.0;
          }
        },
        partial_column_, 0);
    residual_x_.col(j) += partial_column_.col(0);
  }
  for (int j = 0; j < nv_; ++j) {
    CentralDifference([&](double h) { qvel_[j] = in.qvel[j] + h; }, partial_column_, 0);
    residual_x_.col(nv_ + j) += partial_column_.col(0);
  }
  for (int j = 0; j < na_; ++j) {
    CentralDifference([&](double h) { act_[j] = in.act[j] + h; }, partial_column_, 0);
    residual_x_.col(2 * nv_ + j) += partial_column_.col(0);
  }
  for (int j = 0; j < nu_; ++j) {
    CentralDifference([&](double h) { ctrl_[j] = in.ctrl[j] + h; }, partial_column_, 0);
    residual_u_.col(j) += partial_column_.col(0);
  }
}

void CostDerivatives::ComputeStageDerivatives(double scale) {
  value_ = 0.0;
  Eigen::Index offset = 0;
  for (const CostTerm& term : cost_->terms()) {
    const Eigen::Index dim = term.dim;
    auto gradient = weighted_gradient_.segment(offset, dim);
    auto hessian_x = weighted_hessian_x_.middleRows(offset, dim);
    auto hessian_u = weighted_hessian_u_.middleRows(offset, dim);
    const double w = scale * term.weight;
    if (term.weight == 0.0) {
      // As in Cost::StageCost: an unused term contributes nothing, even if its norm saturates.
      gradient.setZero();
      hessian_x.setZero();
      hessian_u.setZero();
    } else if (IsSeparable(term.norm.type)) {
      auto diagonal = hessian_diagonal_.segment(offset, dim);
      value_ += w * NormDiagonal(term.norm, residual_.segment(offset, dim), gradient, diagonal);
      gradient *= w;
      diagonal *= w;
      hessian_x.noalias() = diagonal.asDiagonal() * residual_x_.middleRows(offset, dim);
      hessian_u.noalias() = diagonal.asDiagonal() * residual_u_.middleRows(offset, dim);
    } else {
      auto hessian = dense_hessian_.topLeftCorner(dim, dim);
      value_ += w * NormDerivatives(term.norm, residual_.segment(offset, dim), gradient, hessian);
      gradient *= w;
      hessian_x.noalias() = w * hessian * residual_x_.middleRows(offset, dim);
      hessian_u.noalias() = w * hessian * residual_u_.middleRows(offset, dim);
    }
    offset += dim;
  }
  cost_x_.noalias() = residual_x_.transpose() * weighted_gradient_;
  cost_u_.noalias() = residual_u_.transpose() * weighted_gradient_;
  cost_xx_.noalias() = residual_x_.transpose() * weighted_hessian_x_;
  cost_uu_.noalias() = residual_u_.transpose() * weighted_hessian_u_;
  cost_ux_.noalias() = residual_u_.transpose() * weighted_hessian_x_;
}

}  // namespace hbmpc::costs
