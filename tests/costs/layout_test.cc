// The term layout of each task against mpc-port.md's tables, and what the variants change.
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <cmath>
#include <string>
#include <vector>

#include "costs/task_cost.h"
#include "tests/costs/h1_scene.h"

namespace hbmpc::costs {
namespace {

using testing::H1Scene;

struct ExpectedTerm {
  std::string name;
  int dim;
  NormType norm;
  double p;
  double q;
  double weight;  // shaped
};

// Copied by hand from mpc-port.md (Stand, Walk, Push tables), in table order.
const std::vector<ExpectedTerm> kStand = {
    {"hb", 1, NormType::kSmoothAbs, 0.01, 0, 0},
    {"height", 1, NormType::kSmoothAbs, 0.1, 0, 100},
    {"com_velocity", 2, NormType::kQuadratic, 0, 0, 10},
    {"joint_velocity", 19, NormType::kQuadratic, 0, 0, 0.01},
    {"balance", 2, NormType::kL22, 0.02, 4, 5},
    {"upright", 8, NormType::kL2, 0.01, 0, 5},
    {"posture", 19, NormType::kQuadratic, 0, 0, 0.025},
    {"move_feet", 2, NormType::kSmoothAbs2, 0.2, 4, 0.625},
    {"control", 19, NormType::kCosh, 0.3, 0, 0.1},
};
const std::vector<ExpectedTerm> kWalk = {
    {"hb", 1, NormType::kSmoothAbs, 0.01, 0, 0},
    {"height", 1, NormType::kSmoothAbs2, 0.1, 4, 5},
    {"pelvis_feet", 1, NormType::kRectify, 0.05, 0, 1},
    {"balance", 2, NormType::kL22, 0.02, 4, 5},
    {"upright", 8, NormType::kL2, 0.01, 0, 5},
    {"posture", 19, NormType::kQuadratic, 0, 0, 0.025},
    {"face_forward", 2, NormType::kSmoothAbs2, 0.5, 3, 1},
    {"walk", 1, NormType::kSmoothAbs2, 0.5, 3, 1},
    {"move_feet", 2, NormType::kSmoothAbs2, 0.2, 4, 0.625},
    {"control", 19, NormType::kCosh, 0.3, 0, 0.1},
    // This project's, beyond the table: off (weight 0) unless a scenario sets weight.friction.
    {"friction", 2, NormType::kQuadratic, 0, 0, 0},
};
const std::vector<ExpectedTerm> kPush = {
    {"hb", 1, NormType::kSmoothAbs, 0.01, 0, 0},
    {"height", 1, NormType::kSmoothAbs, 0.1, 0, 5},
    {"com_velocity", 2, NormType::kQuadratic, 0, 0, 10},
    {"joint_velocity", 19, NormType::kQuadratic, 0, 0, 0.01},
    {"balance", 2, NormType::kL22, 0.02, 4, 5},
    {"upright", 8, NormType::kL2, 0.01, 0, 5},
    {"base_position", 7, NormType::kQuadratic, 0, 0, 0.025},
    {"posture", 19, NormType::kQuadratic, 0, 0, 0.025},
    {"move_feet", 2, NormType::kSmoothAbs2, 0.2, 4, 0.625},
    {"control", 19, NormType::kCosh, 0.3, 0, 0.1},
    {"goal_distance", 3, NormType::kSmoothAbs, 0.1, 0, 37},
    {"left_hand_box", 3, NormType::kSmoothAbs, 0.1, 0, 10},
    {"right_hand_box", 3, NormType::kSmoothAbs, 0.1, 0, 10},
};

struct Case {
  const char* task;
  const std::vector<ExpectedTerm>* terms;
  int total_dim;
};

class LayoutTest : public ::testing::TestWithParam<Case> {};

void ExpectLayout(const Cost& cost, const std::vector<ExpectedTerm>& expected, bool hb_variant) {
  ASSERT_EQ(cost.terms().size(), expected.size());
  for (size_t i = 0; i < expected.size(); ++i) {
    const CostTerm& term = cost.terms()[i];
    const ExpectedTerm& want = expected[i];
    SCOPED_TRACE(want.name);
    EXPECT_EQ(term.name, want.name);
    EXPECT_EQ(term.dim, want.dim);
    EXPECT_EQ(term.norm.type, want.norm);
    if (NormParameterCount(want.norm) >= 1) {
      EXPECT_DOUBLE_EQ(term.norm.p, want.p);
    }
    if (NormParameterCount(want.norm) >= 2) {
      EXPECT_DOUBLE_EQ(term.norm.q, want.q);
    }
    const double weight = hb_variant ? (want.name == "hb" ? 1.0 : 0.0) : want.weight;
    EXPECT_DOUBLE_EQ(term.weight, weight);
  }
}

TEST_P(LayoutTest, ShapedMatchesTheTable) {
  const Case& c = GetParam();
  H1Scene scene(c.task);
  const auto cost = MakeTaskCost(scene.m.get(), c.task, "shaped");
  EXPECT_EQ(cost->residual_dim(), c.total_dim);
  ExpectLayout(*cost, *c.terms, /*hb_variant=*/false);
}

TEST_P(LayoutTest, HbKeepsEveryTermButWeighsOnlyHb) {
  const Case& c = GetParam();
  H1Scene scene(c.task);
  const auto cost = MakeTaskCost(scene.m.get(), c.task, "hb");
  EXPECT_EQ(cost->residual_dim(), c.total_dim);
  ExpectLayout(*cost, *c.terms, /*hb_variant=*/true);
  const auto shaped = MakeTaskCost(scene.m.get(), c.task, "shaped");
  EXPECT_EQ(cost->ParameterNames(), shaped->ParameterNames());
}

// Both variants compute the same residual; only the weights, hence the stage cost, differ.
TEST_P(LayoutTest, VariantsShareTheResidualAndWeighItDifferently) {
  const Case& c = GetParam();
  H1Scene scene(c.task);
  scene.d->qvel[8] = 0.3;  // something for the shaped terms to see
  scene.Forward();
  const auto shaped = MakeTaskCost(scene.m.get(), c.task, "shaped");
  const auto hb = MakeTaskCost(scene.m.get(), c.task, "hb");
  const std::vector<double> r = testing::ResidualAt(*shaped, scene.m.get(), scene.Inputs());
  EXPECT_EQ(r, testing::ResidualAt(*hb, scene.m.get(), scene.Inputs()));
  // hb: exactly the SmoothAbs(0.01) of r_max − r_hb.
  const double smooth_abs = std::sqrt(r[0] * r[0] + 1e-4) - 0.01;
  EXPECT_NEAR(hb->StageCost(r.data()), smooth_abs, 1e-12 * (1.0 + smooth_abs));
  // shaped: Σ w n over the table's terms, the hb entry not included.
  double expected = 0.0;
  int offset = 0;
  for (const CostTerm& term : shaped->terms()) {
    expected += term.weight * NormValue(term.norm, Eigen::Map<const Eigen::VectorXd>(
                                                       r.data() + offset, term.dim));
    offset += term.dim;
  }
  EXPECT_NEAR(shaped->StageCost(r.data()), expected, 1e-12 * expected);
  EXPECT_GT(shaped->StageCost(r.data()), 0.0);
}

std::string TaskName(const ::testing::TestParamInfo<Case>& param) { return param.param.task; }

INSTANTIATE_TEST_SUITE_P(Tasks, LayoutTest,
                         ::testing::Values(Case{"stand", &kStand, 73}, Case{"walk", &kWalk, 58},
                                           Case{"push", &kPush, 89}),
                         TaskName);

}  // namespace
}  // namespace hbmpc::costs
