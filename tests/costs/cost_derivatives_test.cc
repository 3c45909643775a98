#include "costs/cost_derivatives.h"

#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include <Eigen/Core>
#include <cmath>
#include <vector>

#include "tests/plan/test_models.h"
#include "tests/support/allocation_counter.h"

namespace hbmpc::costs {
namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;
using RowMajor = CostDerivatives::RowMajorMatrix;

// A free-floating box with an arm on a hinge, a motor and an integrator actuator (na = 1), no
// contacts (smooth everywhere): nq 8, nv 7, na 1, ndx 15, nu 2.
constexpr char kXml[] = R"(
<mujoco model="cost_derivatives">
  <option timestep="0.01"/>
  <worldbody>
    <body name="base" pos="0 0 1">
      <freejoint name="root"/>
      <geom type="box" size="0.1 0.05 0.03" mass="1" contype="0" conaffinity="0"/>
      <body name="arm" pos="0.1 0 0">
        <joint name="hinge" type="hinge" axis="0 1 0" damping="0.1"/>
        <geom type="capsule" fromto="0 0 0 0.2 0 0" size="0.02" mass="0.2" contype="0"
              conaffinity="0"/>
        <site name="tip" pos="0.2 0 0"/>
      </body>
    </body>
  </worldbody>
  <actuator>
    <motor name="motor" joint="hinge" ctrllimited="true" ctrlrange="-1 1"/>
    <general name="integrator" joint="hinge" dyntype="integrator" gainprm="2"
             ctrllimited="true" ctrlrange="-1 1"/>
  </actuator>
  <sensor>
    <framepos name="tip_pos" objtype="site" objname="tip"/>
    <framezaxis name="base_z" objtype="xbody" objname="base"/>
    <velocimeter name="tip_vel" site="tip"/>
    <accelerometer name="tip_acc" site="tip"/>
    <actuatorfrc name="motor_force" actuator="motor"/>
  </sensor>
</mujoco>
)";

// Sensor addresses in kXml's order: tip_pos 0..2, base_z 3..5, tip_vel 6..8, tip_acc 9..11,
// motor_force 12.
class TestCost : public Cost {
 public:
  TestCost() {
    SetTerms({{"height", 1, {NormType::kSmoothAbs, 0.1}, 2.0},
              {"tilt", 2, {NormType::kL2, 0.1}, 1.5},
              {"tip_velocity", 3, {NormType::kQuadratic}, 0.5},
              {"acceleration", 1, {NormType::kCosh, 2.0}, 0.1},
              {"orientation", 1, {NormType::kQuadratic}, 3.0},
              {"joint", 2, {NormType::kL22, 0.2, 4.0}, 1.0},
              {"control", 2, {NormType::kSmoothAbs2, 0.2, 3.0}, 0.7},
              {"unused", 1, {NormType::kQuadratic}, 0.0}});
  }
  void Residual(const mjModel*, const ResidualInputs& in, double* r) const override {
    const double* s = in.sensordata;
    r[0] = s[2] - 0.8;
    r[1] = s[3];
    r[2] = s[4];
    r[3] = s[6];
    r[4] = s[7];
    r[5] = s[8];
    r[6] = 0.1 * (s[11] - 9.81);
    // Reads the quaternion explicitly, so the qpos tangent path matters.
    r[7] = in.qpos[3] * in.qpos[2] + in.qpos[4] * in.qpos[5] - 0.5;
    r[8] = in.qvel[6] + 0.3 * in.qpos[7];
    r[9] = in.act[0] - 0.2;
    r[10] = in.ctrl[0] - 0.1;
    r[11] = s[12] * in.ctrl[1] + 0.05;
    r[12] = in.qvel[0] * 100.0;
  }
};

class CostDerivativesTest : public ::testing::Test {
 protected:
  void SetUp() override {
    model_ = plan::testing::LoadXmlString(kXml);
    m_ = model_.get();
    d_ = mj_makeData(m_);
    ndx_ = 2 * m_->nv + m_->na;
    ASSERT_EQ(m_->nv, 7);
    ASSERT_EQ(m_->na, 1);
    ASSERT_EQ(m_->nu, 2);
    ASSERT_EQ(m_->nsensordata, 13);
    // A generic state: tilted, moving, with the arm bent and the integrator charged.
    const double quat[4] = {0.9, 0.2, -0.3, 0.25};
    double norm = 0;
    for (double q : quat) norm += q * q;
    for (int i = 0; i < 4; ++i) d_->qpos[3 + i] = quat[i] / std::sqrt(norm);
    d_->qpos[0] = 0.1;
    d_->qpos[1] = -0.2;
    d_->qpos[2] = 0.9;
    d_->qpos[7] = 0.4;
    const double qvel[7] = {0.3, -0.1, 0.2, 0.5, -0.4, 0.3, 1.1};
    for (int i = 0; i < 7; ++i) d_->qvel[i] = qvel[i];
    d_->act[0] = 0.35;
    d_->ctrl[0] = 0.45;
    d_->ctrl[1] = -0.3;
    mj_forward(m_, d_);
    qpos0_.assign(d_->qpos, d_->qpos + m_->nq);
    qvel0_.assign(d_->qvel, d_->qvel + m_->nv);
    act0_.assign(d_->act, d_->act + m_->na);
    ctrl0_.assign(d_->ctrl, d_->ctrl + m_->nu);
  }
  void TearDown() override { mj_deleteData(d_); }

  // Sets (x ⊕ dx, u + du), runs mj_forward (the sensor stage mj_step runs at x_t) and returns the
  // inputs a residual sees.
  ResidualInputs PerturbedInputs(const VectorXd& dx, const VectorXd& du) {
    std::copy(qpos0_.begin(), qpos0_.end(), d_->qpos);
    mj_integratePos(m_, d_->qpos, dx.data(), 1.0);
    for (int i = 0; i < m_->nv; ++i) d_->qvel[i] = qvel0_[i] + dx[m_->nv + i];
    for (int i = 0; i < m_->na; ++i) d_->act[i] = act0_[i] + dx[2 * m_->nv + i];
    for (int i = 0; i < m_->nu; ++i) d_->ctrl[i] = ctrl0_[i] + du[i];
    mj_forward(m_, d_);
    return {d_->sensordata, d_->qpos, d_->qvel, d_->act, d_->ctrl, d_->time};
  }

  // The residual and the stage cost straight through physics.
  VectorXd ResidualThroughPhysics(const VectorXd& dx, const VectorXd& du) {
    VectorXd r(cost_.residual_dim());
    cost_.Residual(m_, PerturbedInputs(dx, du), r.data());
    return r;
  }

  // Full central finite differences of the residual through physics: [r_x r_u].
  void FullFiniteDifferences(MatrixXd* r_x, MatrixXd* r_u) {
    const double h = 1e-6;
    const int nr = cost_.residual_dim();
    r_x->resize(nr, ndx_);
    r_u->resize(nr, m_->nu);
    const VectorXd zero_u = VectorXd::Zero(m_->nu), zero_x = VectorXd::Zero(ndx_);
    for (int j = 0; j < ndx_; ++j) {
      VectorXd dx = zero_x;
      dx[j] = h;
      const VectorXd plus = ResidualThroughPhysics(dx, zero_u);
      dx[j] = -h;
      r_x->col(j) = (plus - ResidualThroughPhysics(dx, zero_u)) / (2 * h);
    }
    for (int j = 0; j < m_->nu; ++j) {
      VectorXd du = zero_u;
      du[j] = h;
      const VectorXd plus = ResidualThroughPhysics(zero_x, du);
      du[j] = -h;
      r_u->col(j) = (plus - ResidualThroughPhysics(zero_x, du)) / (2 * h);
    }
    PerturbedInputs(zero_x, zero_u);
  }

  // Sensor Jacobians from mjd_transitionFD at the base state: the 7th output is ds/dx, the 8th
  // ds/du (the 2.2.2 header swaps their labels; SensorJacobianLayout checks this).
  void TransitionSensorJacobians(bool centered, RowMajor* ds_dx, RowMajor* ds_du) {
    PerturbedInputs(VectorXd::Zero(ndx_), VectorXd::Zero(m_->nu));
    const int ns = m_->nsensordata;
    RowMajor a(ndx_, ndx_), b(ndx_, m_->nu);
    ds_dx->resize(ns, ndx_);
    ds_du->resize(ns, m_->nu);
    mjd_transitionFD(m_, d_, 1e-6, centered ? 1 : 0, a.data(), b.data(), ds_dx->data(),
                     ds_du->data());
    mj_forward(m_, d_);
  }

  // Central finite differences of the sensordata through mj_forward: [ds/dx ds/du].
  void SensorFiniteDifferences(MatrixXd* fd_x, MatrixXd* fd_u) {
    const double h = 1e-6;
    const int ns = m_->nsensordata;
    fd_x->resize(ns, ndx_);
    fd_u->resize(ns, m_->nu);
    const VectorXd zero_u = VectorXd::Zero(m_->nu), zero_x = VectorXd::Zero(ndx_);
    auto sensors = [&](const VectorXd& dx, const VectorXd& du) {
      PerturbedInputs(dx, du);
      return VectorXd(Eigen::Map<const VectorXd>(d_->sensordata, ns));
    };
    for (int j = 0; j < ndx_; ++j) {
      VectorXd dx = zero_x;
      dx[j] = h;
      const VectorXd plus = sensors(dx, zero_u);
      dx[j] = -h;
      fd_x->col(j) = (plus - sensors(dx, zero_u)) / (2 * h);
    }
    for (int j = 0; j < m_->nu; ++j) {
      VectorXd du = zero_u;
      du[j] = h;
      const VectorXd plus = sensors(zero_x, du);
      du[j] = -h;
      fd_u->col(j) = (plus - sensors(zero_x, du)) / (2 * h);
    }
    PerturbedInputs(zero_x, zero_u);
  }

  ResidualInputs BaseInputs() {
    return PerturbedInputs(VectorXd::Zero(ndx_), VectorXd::Zero(m_->nu));
  }

  static double RelativeError(const MatrixXd& actual, const MatrixXd& expected) {
    return (actual - expected).norm() / std::max(expected.norm(), 1e-300);
  }

  plan::testing::ModelPtr model_;
  const mjModel* m_ = nullptr;
  mjData* d_ = nullptr;
  int ndx_ = 0;
  std::vector<double> qpos0_, qvel0_, act0_, ctrl0_;
  TestCost cost_;
};

TEST_F(CostDerivativesTest, SensorJacobianLayout) {
  // Forward differences, as the planner uses them.
  RowMajor ds_dx, ds_du;
  TransitionSensorJacobians(false, &ds_dx, &ds_du);
  MatrixXd fd_x, fd_u;
  SensorFiniteDifferences(&fd_x, &fd_u);
  EXPECT_LT(RelativeError(ds_dx, fd_x), 1e-5);
  EXPECT_LT(RelativeError(ds_du, fd_u), 1e-5);
  // The motor force sensor reads ctrl directly (gear 1).
  EXPECT_NEAR(ds_du(12, 0), 1.0, 1e-8);
}

// MuJoCo 2.2.2 quirk this project depends on knowing: with centered = 1, the sensor derivatives
// with respect to controls inside their range come out with the wrong sign (ds/dx and the
// one-sided differences at a control limit are right). Planners must use forward differences.
TEST_F(CostDerivativesTest, CenteredControlSensorDerivativeIsSignFlipped) {
  RowMajor ds_dx, ds_du;
  TransitionSensorJacobians(true, &ds_dx, &ds_du);
  MatrixXd fd_x, fd_u;
  SensorFiniteDifferences(&fd_x, &fd_u);
  EXPECT_LT(RelativeError(ds_dx, fd_x), 1e-6);
  EXPECT_LT(RelativeError(-ds_du, fd_u), 1e-6);
}

TEST_F(CostDerivativesTest, ResidualJacobiansMatchFullFiniteDifferences) {
  MatrixXd fd_x, fd_u;
  FullFiniteDifferences(&fd_x, &fd_u);
  {
    RowMajor ds_dx, ds_du;
    TransitionSensorJacobians(false, &ds_dx, &ds_du);
    CostDerivatives derivatives(m_, &cost_);
    derivatives.ComputeResidualJacobians(BaseInputs(), ds_dx.data(), ds_du.data());
    VectorXd r(cost_.residual_dim());
    cost_.Residual(m_, BaseInputs(), r.data());
    EXPECT_EQ(derivatives.residual(), r);
    // Forward-differenced sensor Jacobians (the planner's setting) carry an O(eps) error.
    const double tolerance = 1e-5;
    EXPECT_LT(RelativeError(derivatives.residual_x(), fd_x), tolerance);
    EXPECT_LT(RelativeError(derivatives.residual_u(), fd_u), tolerance);
    // Every row must be right, not only the large ones.
    for (int i = 0; i < cost_.residual_dim(); ++i) {
      EXPECT_LT((derivatives.residual_x().row(i) - fd_x.row(i)).norm(),
                tolerance * std::max(1.0, fd_x.row(i).norm()))
          << "row " << i;
    }
  }
}

TEST_F(CostDerivativesTest, StageGradientMatchesFullFiniteDifferences) {
  RowMajor ds_dx, ds_du;
  TransitionSensorJacobians(false, &ds_dx, &ds_du);
  const double scale = 1.0 / 24;
  CostDerivatives derivatives(m_, &cost_);
  derivatives.ComputeResidualJacobians(BaseInputs(), ds_dx.data(), ds_du.data());
  derivatives.ComputeStageDerivatives(scale);
  const VectorXd r = ResidualThroughPhysics(VectorXd::Zero(ndx_), VectorXd::Zero(m_->nu));
  EXPECT_NEAR(derivatives.value(), scale * cost_.StageCost(r.data()), 1e-15);

  const double h = 1e-6;
  VectorXd fd_x(ndx_), fd_u(m_->nu);
  auto stage = [&](const VectorXd& dx, const VectorXd& du) {
    return scale * cost_.StageCost(ResidualThroughPhysics(dx, du).data());
  };
  const VectorXd zero_u = VectorXd::Zero(m_->nu), zero_x = VectorXd::Zero(ndx_);
  for (int j = 0; j < ndx_; ++j) {
    VectorXd dx = zero_x;
    dx[j] = h;
    const double plus = stage(dx, zero_u);
    dx[j] = -h;
    fd_x[j] = (plus - stage(dx, zero_u)) / (2 * h);
  }
  for (int j = 0; j < m_->nu; ++j) {
    VectorXd du = zero_u;
    du[j] = h;
    const double plus = stage(zero_x, du);
    du[j] = -h;
    fd_u[j] = (plus - stage(zero_x, du)) / (2 * h);
  }
  EXPECT_LT(RelativeError(derivatives.cost_x(), fd_x), 1e-5);
  EXPECT_LT(RelativeError(derivatives.cost_u(), fd_u), 1e-5);
}

TEST_F(CostDerivativesTest, GaussNewtonHessianIsJacobianSandwich) {
  RowMajor ds_dx, ds_du;
  TransitionSensorJacobians(false, &ds_dx, &ds_du);
  const double scale = 0.25;
  CostDerivatives derivatives(m_, &cost_);
  derivatives.ComputeResidualJacobians(BaseInputs(), ds_dx.data(), ds_du.data());
  derivatives.ComputeStageDerivatives(scale);

  // Block-diagonal H = scale · w_k ∇²n_k from the dense routine for every term (separable ones
  // included, so the diagonal fast path is checked against it).
  const int nr = cost_.residual_dim();
  MatrixXd hessian = MatrixXd::Zero(nr, nr);
  VectorXd gradient = VectorXd::Zero(nr);
  int offset = 0;
  for (const CostTerm& term : cost_.terms()) {
    VectorXd g(term.dim);
    MatrixXd block(term.dim, term.dim);
    NormDerivatives(term.norm, derivatives.residual().segment(offset, term.dim), g, block);
    hessian.block(offset, offset, term.dim, term.dim) = scale * term.weight * block;
    gradient.segment(offset, term.dim) = scale * term.weight * g;
    offset += term.dim;
  }
  const MatrixXd& r_x = derivatives.residual_x();
  const MatrixXd& r_u = derivatives.residual_u();
  const MatrixXd expected_xx = r_x.transpose() * hessian * r_x;
  const MatrixXd expected_uu = r_u.transpose() * hessian * r_u;
  const MatrixXd expected_ux = r_u.transpose() * hessian * r_x;
  // Same formula, different summation order: equal to rounding.
  EXPECT_LT(RelativeError(derivatives.cost_xx(), expected_xx), 1e-13);
  EXPECT_LT(RelativeError(derivatives.cost_uu(), expected_uu), 1e-13);
  EXPECT_LT(RelativeError(derivatives.cost_ux(), expected_ux), 1e-13);
  EXPECT_LT(RelativeError(derivatives.cost_x(), r_x.transpose() * gradient), 1e-13);
  EXPECT_LT(RelativeError(derivatives.cost_u(), r_u.transpose() * gradient), 1e-13);
  // The Gauss–Newton Hessian of convex norms is positive semidefinite.
  EXPECT_GT(derivatives.cost_uu().trace(), 0.0);
}

TEST_F(CostDerivativesTest, ZeroWeightTermContributesNothing) {
  RowMajor ds_dx, ds_du;
  TransitionSensorJacobians(false, &ds_dx, &ds_du);
  CostDerivatives derivatives(m_, &cost_);
  derivatives.ComputeResidualJacobians(BaseInputs(), ds_dx.data(), ds_du.data());
  derivatives.ComputeStageDerivatives(1.0);
  const VectorXd c_x = derivatives.cost_x();
  const MatrixXd c_xx = derivatives.cost_xx();
  // The unused term (weight 0) reads qvel[0] · 100: giving it weight changes c_xx(7, 7).
  cost_.SetParameter("weight.unused", 1.0);
  derivatives.ComputeStageDerivatives(1.0);
  EXPECT_NEAR(derivatives.cost_xx()(7, 7) - c_xx(7, 7), 1e4, 1e-6);
  EXPECT_NEAR(derivatives.cost_x()[7] - c_x[7], 100.0 * 100.0 * qvel0_[0], 1e-6);
}

TEST_F(CostDerivativesTest, DoesNotAllocate) {
  RowMajor ds_dx, ds_du;
  TransitionSensorJacobians(false, &ds_dx, &ds_du);
  CostDerivatives derivatives(m_, &cost_);
  const ResidualInputs in = BaseInputs();
  testing::CountAllocations allocations;
  derivatives.ComputeResidualJacobians(in, ds_dx.data(), ds_du.data());
  derivatives.ComputeStageDerivatives(0.5);
  EXPECT_EQ(allocations.count(), 0);
}

}  // namespace
}  // namespace hbmpc::costs
