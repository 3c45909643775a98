#include "mpc_server/rollout/rollout.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

#include "tests/mpc_server/rollout/point_mass.h"
#include "tests/support/allocation_counter.h"

namespace hbmpc::mpc_server::rollout {
namespace {

using mpc_server::PlannerState;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

plan::Plan MakePlan(plan::Interpolation interpolation, std::vector<double> times,
                    std::vector<double> actions) {
  plan::Plan p;
  p.interpolation = interpolation;
  p.nu = 2;
  p.times = std::move(times);
  p.actions = std::move(actions);
  return p;
}

PlannerState StartState() {
  PlannerState s;
  s.time = 1.0;
  s.qpos = {0.1, -0.2};
  s.qvel = {0.3, 0.0};
  return s;
}

// Counts MuJoCo warnings instead of printing them (and writing MUJOCO_LOG.TXT).
class WarningCounter {
 public:
  WarningCounter() : previous_(mju_user_warning) {
    count_ = 0;
    mju_user_warning = [](const char*) { ++count_; };
  }
  ~WarningCounter() { mju_user_warning = previous_; }
  int count() const { return count_; }

 private:
  static inline int count_ = 0;
  void (*previous_)(const char*);
};

class RolloutTest : public ::testing::Test {
 protected:
  plan::testing::ModelPtr model_ = testing::PointMassModel();
  testing::PointMassCost cost_{0.5, 0.3};
};

double Clamp(double u) { return std::min(std::max(u, -1.0), 1.0); }

TEST_F(RolloutTest, EqualsSteppingByHand) {
  const mjModel* m = model_.get();
  // Linear between (0.5, -0.4) at t = 1.0 and (-0.7, 1.5) at t = 1.2; the y action crosses the
  // ctrlrange limit 1 at t ≈ 1.158 and is clamped from there on.
  const plan::Plan policy =
      MakePlan(plan::Interpolation::kLinear, {1.0, 1.2}, {0.5, -0.4, -0.7, 1.5});
  const int steps = 20;
  Trajectory trajectory(m, cost_.residual_dim(), steps);
  RolloutWorker worker(m);
  const double total = worker.Rollout(StartState(), policy, cost_, &trajectory);
  ASSERT_FALSE(trajectory.diverged());

  mjData* d = mj_makeData(m);
  d->time = 1.0;
  d->qpos[0] = 0.1;
  d->qpos[1] = -0.2;
  d->qvel[0] = 0.3;
  double sum = 0;
  for (int t = 0; t < steps; ++t) {
    const double time = d->time;
    EXPECT_NEAR(trajectory.time(t), 1.0 + 0.01 * t, 1e-12);
    EXPECT_DOUBLE_EQ(trajectory.time(t), time);
    // The hand-written interpolation may round differently from the evaluator's: compare to 1e-12.
    for (int k = 0; k < 2; ++k) {
      EXPECT_NEAR(trajectory.qpos(t)[k], d->qpos[k], 1e-12) << "t " << t;
      EXPECT_NEAR(trajectory.qvel(t)[k], d->qvel[k], 1e-12) << "t " << t;
    }
    const double x_t[2] = {d->qpos[0], d->qpos[1]};
    const double v_t[2] = {d->qvel[0], d->qvel[1]};
    if (t < steps - 1) {
      const double s = (time - 1.0) / 0.2;
      d->ctrl[0] = Clamp(0.5 + s * (-0.7 - 0.5));
      d->ctrl[1] = Clamp(-0.4 + s * (1.5 - -0.4));
      mj_step(m, d);
    } else {
      // The last knot keeps u_{T−2} and gets mj_forward at x_{T−1}.
      mj_forward(m, d);
    }
    EXPECT_NEAR(trajectory.ctrl(t)[0], d->ctrl[0], 1e-12) << "t " << t;
    EXPECT_NEAR(trajectory.ctrl(t)[1], d->ctrl[1], 1e-12) << "t " << t;
    // The sensordata of knot t describes x_t, not the state after the step.
    EXPECT_EQ(trajectory.sensordata(t)[0], trajectory.qpos(t)[0]);
    EXPECT_EQ(trajectory.sensordata(t)[1], trajectory.qpos(t)[1]);
    EXPECT_EQ(trajectory.sensordata(t)[3], trajectory.qvel(t)[0]);
    EXPECT_EQ(trajectory.sensordata(t)[4], trajectory.qvel(t)[1]);

    const double r[6] = {x_t[0] - 0.5, x_t[1] - 0.3, v_t[0], v_t[1], d->ctrl[0], d->ctrl[1]};
    for (int k = 0; k < 6; ++k)
      EXPECT_NEAR(trajectory.residual(t)[k], r[k], 1e-12) << t << " " << k;
    const double stage = 0.5 * (r[0] * r[0] + r[1] * r[1]) + 0.05 * (r[2] * r[2] + r[3] * r[3]) +
                         0.005 * (r[4] * r[4] + r[5] * r[5]);
    EXPECT_NEAR(trajectory.cost(t), stage, 1e-12);
    sum += stage;
  }
  mj_deleteData(d);
  EXPECT_EQ(trajectory.ctrl(steps - 1)[0], trajectory.ctrl(steps - 2)[0]);
  EXPECT_EQ(trajectory.ctrl(steps - 2)[1], 1.0);  // clamped
  EXPECT_NEAR(total, sum / steps, 1e-12);
  EXPECT_EQ(trajectory.total_return(), total);
}

TEST_F(RolloutTest, ReturnIsTheMeanStageCost) {
  const mjModel* m = model_.get();
  const plan::Plan policy =
      MakePlan(plan::Interpolation::kCubic, {1.0, 1.1, 1.3}, {0.2, 0.1, -0.5, 0.4, 0.9, -0.9});
  for (int steps : {1, 2, 7}) {
    Trajectory trajectory(m, cost_.residual_dim(), steps);
    RolloutWorker worker(m);
    const double total = worker.Rollout(StartState(), policy, cost_, &trajectory);
    double sum = 0;
    for (int t = 0; t < steps; ++t) {
      sum += cost_.StageCost(trajectory.residual(t));
      EXPECT_EQ(trajectory.cost(t), cost_.StageCost(trajectory.residual(t)));
    }
    EXPECT_DOUBLE_EQ(total, sum / steps) << steps << " knots";
    if (steps == 1) {
      // One knot: the policy's own u_0 (the cubic's first knot), no step taken.
      EXPECT_EQ(trajectory.ctrl(0)[0], 0.2);
      EXPECT_EQ(trajectory.ctrl(0)[1], 0.1);
    }
  }
}

TEST_F(RolloutTest, HoldsControlsWhereThePlanHasRunOut) {
  const mjModel* m = model_.get();
  // Runs out after t = 1.035: the last evaluated knot is t = 1.03.
  const plan::Plan policy = MakePlan(plan::Interpolation::kLinear, {1.0, 1.035}, {0, 0, 0.7, -0.7});
  Trajectory trajectory(m, cost_.residual_dim(), 10);
  RolloutWorker worker(m);
  worker.Rollout(StartState(), policy, cost_, &trajectory);
  const double u3 = 0.7 * (0.03 / 0.035);
  EXPECT_NEAR(trajectory.ctrl(3)[0], u3, 1e-12);
  for (int t = 4; t < 10; ++t) {
    EXPECT_EQ(trajectory.ctrl(t)[0], trajectory.ctrl(3)[0]) << t;
    EXPECT_EQ(trajectory.ctrl(t)[1], trajectory.ctrl(3)[1]) << t;
  }

  // A plan over before the state's time: the state's ctrl is held throughout.
  PlannerState state = StartState();
  state.ctrl = {0.25, -0.125};
  const plan::Plan stale = MakePlan(plan::Interpolation::kZero, {0.0, 0.5}, {1, 1, 1, 1});
  worker.Rollout(state, stale, cost_, &trajectory);
  for (int t = 0; t < 10; ++t) {
    EXPECT_EQ(trajectory.ctrl(t)[0], 0.25);
    EXPECT_EQ(trajectory.ctrl(t)[1], -0.125);
  }
}

TEST_F(RolloutTest, NanControlDiverges) {
  const mjModel* m = model_.get();
  Trajectory trajectory(m, cost_.residual_dim(), 20);
  RolloutWorker worker(m);
  // kZero: NaN from the second knot (t = 1.045) on, i.e. from rollout knot 5 (t = 1.05).
  const plan::Plan policy =
      MakePlan(plan::Interpolation::kZero, {1.0, 1.045, 1.5}, {0.1, 0.1, kNaN, 0.1, 0.1, 0.1});
  WarningCounter warnings;
  const double total = worker.Rollout(StartState(), policy, cost_, &trajectory);
  EXPECT_TRUE(trajectory.diverged());
  EXPECT_EQ(trajectory.diverged_at(), 5);
  EXPECT_EQ(total, std::numeric_limits<double>::infinity());
  EXPECT_EQ(trajectory.total_return(), total);
  for (int t = 0; t < 5; ++t) EXPECT_TRUE(std::isfinite(trajectory.cost(t))) << t;

  // Reusing the trajectory for a good rollout clears the mark.
  const plan::Plan good = MakePlan(plan::Interpolation::kZero, {1.0}, {0.1, 0.1});
  EXPECT_TRUE(std::isfinite(worker.Rollout(StartState(), good, cost_, &trajectory)));
  EXPECT_FALSE(trajectory.diverged());
  EXPECT_EQ(trajectory.diverged_at(), -1);
}

TEST_F(RolloutTest, HugeVelocityDivergesThroughTheMuJoCoWarning) {
  const mjModel* m = model_.get();
  Trajectory trajectory(m, cost_.residual_dim(), 20);
  RolloutWorker worker(m);
  PlannerState state = StartState();
  state.qvel = {2e10, 0};  // finite, but above mjMAXVAL: mj_step warns and resets
  const plan::Plan policy = MakePlan(plan::Interpolation::kZero, {1.0}, {0.1, 0.1});
  WarningCounter warnings;
  EXPECT_EQ(worker.Rollout(state, policy, cost_, &trajectory),
            std::numeric_limits<double>::infinity());
  EXPECT_EQ(trajectory.diverged_at(), 0);
  EXPECT_EQ(warnings.count(), 1);
  // The warning count lives in the mjData: the next rollout from a good state is clean.
  EXPECT_TRUE(std::isfinite(worker.Rollout(StartState(), policy, cost_, &trajectory)));
}

TEST_F(RolloutTest, ResultDoesNotDependOnWhatTheDataRanBefore) {
  const mjModel* m = model_.get();
  const plan::Plan a = MakePlan(plan::Interpolation::kCubic, {1.0, 1.1, 1.2}, {1, 0, 0, 1, -1, -1});
  const plan::Plan b = MakePlan(plan::Interpolation::kZero, {1.0}, {-1, 1});
  Trajectory first(m, cost_.residual_dim(), 30), other(m, cost_.residual_dim(), 30),
      again(m, cost_.residual_dim(), 30);
  RolloutWorker worker(m);
  worker.Rollout(StartState(), a, cost_, &first);
  PlannerState moved = StartState();
  moved.qpos = {3, 4};
  moved.time = 7;
  worker.Rollout(moved, b, cost_, &other);
  worker.data()->qfrc_applied[0] = 5;  // stray input a caller might leave behind
  worker.Rollout(StartState(), a, cost_, &again);
  EXPECT_EQ(first.total_return(), again.total_return());
  for (int t = 0; t < 30; ++t) {
    EXPECT_EQ(first.qpos(t)[0], again.qpos(t)[0]);
    EXPECT_EQ(first.qvel(t)[1], again.qvel(t)[1]);
  }
}

// A box resting on a plane: contacts make the constraint solver (and its warm start) matter.
constexpr char kBoxOnPlaneXml[] = R"(
<mujoco model="box_on_plane">
  <option timestep="0.005"/>
  <worldbody>
    <geom type="plane" size="5 5 0.1"/>
    <body name="box" pos="0 0 0.1">
      <freejoint/>
      <geom type="box" size="0.1 0.2 0.1" mass="1"/>
    </body>
  </worldbody>
</mujoco>
)";

class HeightCost : public costs::Cost {
 public:
  HeightCost() { SetTerms({{"height", 1, costs::Norm{costs::NormType::kQuadratic, 0, 0}, 1.0}}); }
  void Residual(const mjModel*, const costs::ResidualInputs& in, double* r) const override {
    r[0] = in.qpos[2];
  }
};

TEST(RolloutContactTest, ResultDoesNotDependOnTheSolverWarmStartLeftBehind) {
  const plan::testing::ModelPtr model = plan::testing::LoadXmlString(kBoxOnPlaneXml);
  const mjModel* m = model.get();
  const HeightCost cost;
  plan::Plan policy;
  policy.nu = 0;
  policy.times = {0.0};
  PlannerState resting;
  resting.qpos = {0, 0, 0.099, 0.9998, 0.02, 0, 0};  // slightly tilted and pressed in
  resting.qvel = {0.3, 0, 0, 0, 0, 1.0};             // sliding and spinning on the plane
  PlannerState dropped;
  dropped.qpos = {1, 1, 0.12, 0.7071, 0, 0.7071, 0};
  dropped.qvel = {0, 0, -2, 3, 0, 0};

  RolloutWorker fresh(m), used(m);
  Trajectory expected(m, 1, 40), other(m, 1, 40), again(m, 1, 40);
  fresh.Rollout(resting, policy, cost, &expected);
  used.Rollout(dropped, policy, cost, &other);
  used.Rollout(resting, policy, cost, &again);
  ASSERT_FALSE(expected.diverged());
  EXPECT_GT(used.data()->ncon, 0);
  for (int t = 0; t < 40; ++t) {
    for (int k = 0; k < 7; ++k) ASSERT_EQ(again.qpos(t)[k], expected.qpos(t)[k]) << t << " " << k;
  }
  EXPECT_EQ(again.total_return(), expected.total_return());
}

TEST_F(RolloutTest, ReuseDoesNotAllocate) {
  const mjModel* m = model_.get();
  const plan::Plan policy =
      MakePlan(plan::Interpolation::kCubic, {1.0, 1.3, 1.7}, {0.2, 0.1, -0.5, 0.4, 0.9, -0.9});
  Trajectory trajectory(m, cost_.residual_dim(), 67);
  RolloutWorker worker(m);
  const PlannerState state = StartState();
  const double first = worker.Rollout(state, policy, cost_, &trajectory);
  double second = 0;
  long allocations = 0;
  {
    testing::CountAllocations count;
    second = worker.Rollout(state, policy, cost_, &trajectory);
    allocations = count.count();
  }
  EXPECT_EQ(allocations, 0);
  EXPECT_EQ(first, second);
}

TEST_F(RolloutTest, RejectsMismatchedSizes) {
  const mjModel* m = model_.get();
  RolloutWorker worker(m);
  const plan::Plan policy = MakePlan(plan::Interpolation::kZero, {1.0}, {0, 0});
  Trajectory wrong_residual(m, cost_.residual_dim() + 1, 5);
  EXPECT_THROW(worker.Rollout(StartState(), policy, cost_, &wrong_residual), std::invalid_argument);
  Trajectory trajectory(m, cost_.residual_dim(), 5);
  PlannerState bad = StartState();
  bad.qvel = {1};
  EXPECT_THROW(worker.Rollout(bad, policy, cost_, &trajectory), std::invalid_argument);
  bad = StartState();
  bad.ctrl = {1, 2, 3};
  EXPECT_THROW(worker.Rollout(bad, policy, cost_, &trajectory), std::invalid_argument);
  EXPECT_THROW(Trajectory(m, 6, 0), std::invalid_argument);
}

}  // namespace
}  // namespace hbmpc::mpc_server::rollout
