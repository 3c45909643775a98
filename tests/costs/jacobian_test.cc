// The residual as a function of (sensordata, qpos, qvel, ctrl) is differentiable and complete:
// the chain rule ∂r/∂s · ds/dx + ∂r/∂x (CostDerivatives, with ds/dx from mjd_transitionFD) equals
// a finite difference of the whole pipeline (perturb the state, mj_forward, residual). A residual
// that read a state quantity some other way than through its inputs would fail here.
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "costs/cost_derivatives.h"
#include "costs/task_cost.h"
#include "model/reset.h"
#include "random/rng.h"
#include "tests/costs/h1_scene.h"

namespace hbmpc::costs {
namespace {

using testing::H1Scene;
using RowMajor = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

constexpr double kEps = 1e-6;

// A generic state near `home`: HumanoidBench's reset noise, some velocity, servo targets off the
// pose, so that no term sits at an exact zero and the actuator forces are not trivial.
void PerturbedHome(H1Scene& scene, uint64_t seed) {
  model::ResetToKeyframe(scene.m.get(), scene.d.get(), "home", seed, 0.01);
  random::Rng rng(random::DeriveSeed(seed, 1));
  for (int i = 0; i < scene.m->nv; ++i) scene.d->qvel[i] = 0.2 * rng.Normal();
  const int key = mj_name2id(scene.m.get(), mjOBJ_KEY, "home");
  for (int i = 0; i < scene.m->nu; ++i) {
    scene.d->ctrl[i] = scene.m->key_ctrl[key * scene.m->nu + i] + rng.Uniform(-0.05, 0.05);
  }
  scene.Forward();
}

// Central differences of f(d) (f writes `rows` values) over the tangent state and the controls,
// each evaluated after mj_forward. Columns: [dqpos (nv), dqvel (nv)] and ctrl.
template <typename F>
void PipelineDifferences(H1Scene& scene, int rows, F&& f, RowMajor* by_state, RowMajor* by_ctrl) {
  const mjModel* m = scene.m.get();
  mjData* d = scene.d.get();
  const int nv = m->nv;
  by_state->setZero(rows, 2 * nv + m->na);
  by_ctrl->setZero(rows, m->nu);
  const std::vector<double> qpos(d->qpos, d->qpos + m->nq);
  std::vector<double> plus(rows), minus(rows), tangent(nv, 0.0);
  const auto column = [&](auto&& set, Eigen::Ref<Eigen::VectorXd> out) {
    set(kEps);
    scene.Forward();
    f(plus.data());
    set(-kEps);
    scene.Forward();
    f(minus.data());
    set(0.0);
    for (int r = 0; r < rows; ++r) out[r] = (plus[r] - minus[r]) / (2 * kEps);
  };
  Eigen::VectorXd col(rows);
  for (int j = 0; j < nv; ++j) {
    column(
        [&](double h) {
          std::copy(qpos.begin(), qpos.end(), d->qpos);
          tangent[j] = 1.0;
          mj_integratePos(m, d->qpos, tangent.data(), h);
          tangent[j] = 0.0;
        },
        col);
    by_state->col(j) = col;
  }
  for (int j = 0; j < nv; ++j) {
    const double v = d->qvel[j];
    column([&](double h) { d->qvel[j] = v + h; }, col);
    by_state->col(nv + j) = col;
  }
  for (int j = 0; j < m->nu; ++j) {
    const double u = d->ctrl[j];
    column([&](double h) { d->ctrl[j] = u + h; }, col);
    by_ctrl->col(j) = col;
  }
  scene.Forward();
}

// Largest |a − b| relative to max(1, |b|), entrywise.
double MaxRelativeError(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  return ((a - b).array().abs() / b.array().abs().max(1.0)).maxCoeff();
}

// mpc-port.md: the 2.2.2 header swaps the labels; the 7th output is ds/dx, the 8th ds/du. Checked
// with forward differences, which is what the planners use.
TEST(TransitionFD, SeventhOutputIsSensorsByStateEighthSensorsByControl) {
  H1Scene scene("stand");
  PerturbedHome(scene, 7);
  const mjModel* m = scene.m.get();
  const int ns = m->nsensordata, ndx = 2 * m->nv + m->na;
  RowMajor a(ndx, ndx), b(ndx, m->nu), ds_dx(ns, ndx), ds_du(ns, m->nu);
  mjd_transitionFD(m, scene.d.get(), kEps, 0, a.data(), b.data(), ds_dx.data(), ds_du.data());
  scene.Forward();
  RowMajor fd_x, fd_u;
  PipelineDifferences(
      scene, ns, [&](double* out) { std::copy_n(scene.d->sensordata, ns, out); }, &fd_x, &fd_u);
  // The foot force sensors carry contact forces, which the one-sided differences of
  // mjd_transitionFD resolve less finely than these central ones; they get their own tolerance.
  std::vector<int> smooth_rows, force_rows;
  for (int i = 0; i < m->nsensor; ++i) {
    for (int k = 0; k < m->sensor_dim[i]; ++k) {
      (m->sensor_type[i] == mjSENS_FORCE ? force_rows : smooth_rows)
          .push_back(m->sensor_adr[i] + k);
    }
  }
  ASSERT_EQ(force_rows.size(), 6u);
  auto rows = [](const RowMajor& matrix, const std::vector<int>& which) {
    Eigen::MatrixXd out(which.size(), matrix.cols());
    for (size_t r = 0; r < which.size(); ++r) out.row(r) = matrix.row(which[r]);
    return out;
  };
  EXPECT_LT(MaxRelativeError(rows(ds_dx, smooth_rows), rows(fd_x, smooth_rows)), 1e-4);
  EXPECT_LT(MaxRelativeError(rows(ds_du, smooth_rows), rows(fd_u, smooth_rows)), 1e-4);
  EXPECT_LT(MaxRelativeError(rows(ds_dx, force_rows), rows(fd_x, force_rows)), 1e-2);
  EXPECT_LT(MaxRelativeError(rows(ds_du, force_rows), rows(fd_u, force_rows)), 1e-2);
  EXPECT_GT(fd_u.cwiseAbs().maxCoeff(), 1.0);  // the actuator forces respond to ctrl
}

// Found here: with centered = 1, MuJoCo 2.2.2 returns ds/du with the wrong sign (ds/dx and the
// transition matrices are right). Nothing may call it centered for sensor Jacobians; if this test
// starts failing, the installed MuJoCo has fixed it.
TEST(TransitionFD, CenteredSensorsByControlHaveTheWrongSignIn222) {
  H1Scene scene("stand");
  PerturbedHome(scene, 7);
  const mjModel* m = scene.m.get();
  const int ns = m->nsensordata, ndx = 2 * m->nv + m->na;
  RowMajor a(ndx, ndx), b(ndx, m->nu), ds_dx(ns, ndx), ds_du(ns, m->nu);
  mjd_transitionFD(m, scene.d.get(), kEps, 1, a.data(), b.data(), ds_dx.data(), ds_du.data());
  scene.Forward();
  RowMajor fd_x, fd_u;
  PipelineDifferences(
      scene, ns, [&](double* out) { std::copy_n(scene.d->sensordata, ns, out); }, &fd_x, &fd_u);
  EXPECT_LT(MaxRelativeError(ds_dx, fd_x), 1e-5);
  EXPECT_LT(MaxRelativeError(-ds_du, fd_u), 1e-5);
}

class ResidualJacobian : public ::testing::TestWithParam<const char*> {};

TEST_P(ResidualJacobian, ChainRuleMatchesTheWholePipeline) {
  const char* task = GetParam();
  H1Scene scene(task);
  // The residual is the same in both variants; hb's weights make every term count in neither.
  const auto cost = MakeTaskCost(scene.m.get(), task, "shaped");
  const mjModel* m = scene.m.get();
  const int ns = m->nsensordata, ndx = 2 * m->nv + m->na, nr = cost->residual_dim();
  for (uint64_t seed : {1u, 2u}) {
    SCOPED_TRACE(seed);
    PerturbedHome(scene, seed);
    RowMajor a(ndx, ndx), b(ndx, m->nu), ds_dx(ns, ndx), ds_du(ns, m->nu);
    // Forward differences, as the planners call it (see the centered-sign test above).
    mjd_transitionFD(m, scene.d.get(), kEps, 0, a.data(), b.data(), ds_dx.data(), ds_du.data());
    scene.Forward();
    CostDerivatives derivatives(m, cost.get(), kEps);
    derivatives.ComputeResidualJacobians(scene.Inputs(), ds_dx.data(), ds_du.data());

    RowMajor fd_x, fd_u;
    PipelineDifferences(
        scene, nr, [&](double* out) { cost->Residual(m, scene.Inputs(), out); }, &fd_x, &fd_u);
    const double error_x = MaxRelativeError(derivatives.residual_x(), fd_x);
    const double error_u = MaxRelativeError(derivatives.residual_u(), fd_u);
    EXPECT_LT(error_x, 1e-4);
    EXPECT_LT(error_u, 1e-4);
    char errors[96];
    std::snprintf(errors, sizeof(errors), "x %.2e u %.2e", error_x, error_u);
    RecordProperty("max_relative_error_seed" + std::to_string(seed), errors);
    // Not vacuous: the residual moves with the state, and (through the hb term's actuator forces
    // and the control term) with ctrl.
    EXPECT_GT(fd_x.cwiseAbs().maxCoeff(), 0.5);
    EXPECT_GT(fd_u.cwiseAbs().maxCoeff(), 0.5);
  }
}

INSTANTIATE_TEST_SUITE_P(Tasks, ResidualJacobian, ::testing::Values("stand", "walk", "push"));

}  // namespace
}  // namespace hbmpc::costs
