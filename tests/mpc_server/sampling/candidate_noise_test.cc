// The candidates' noise scales: relative to each actuator's control range (MJPC's convention) or
// the same in ctrl units for every actuator (the absolute_noise setting).

#include "mpc_server/sampling/candidate_noise.h"

#include <gtest/gtest.h>

#include <memory>
#include <stdexcept>
#include <vector>

#include "model/model.h"
#include "mpc_server/planner_factory.h"
#include "mpc_server/sampling/sampling_planner.h"
#include "tests/plan/test_models.h"

namespace hbmpc::mpc_server::sampling {
namespace {

// The arm: a shoulder servo without a range, an elbow servo over [-2, 2], an integrator without.
TEST(NoiseScales, RelativeScalesByHalfTheRangeWhereThereIsOne) {
  const auto model = plan::testing::ArmModel();
  std::vector<double> scales(model->nu);
  NoiseScales(model.get(), 0.1, /*absolute=*/false, scales.data());
  EXPECT_DOUBLE_EQ(scales[0], 0.1);
  EXPECT_DOUBLE_EQ(scales[1], 0.2);  // 0.1 · ½ · 4
  EXPECT_DOUBLE_EQ(scales[2], 0.1);
}

TEST(NoiseScales, AbsoluteIsTheSameForEveryActuator) {
  const auto model = plan::testing::ArmModel();
  std::vector<double> scales(model->nu);
  NoiseScales(model.get(), 0.1, /*absolute=*/true, scales.data());
  EXPECT_EQ(scales, std::vector<double>(3, 0.1));
}

// The H1: a hip roll spans [-0.43, 0.43] rad and a hip pitch [-3.14, 2.53].
TEST(AbsoluteNoiseSetting, TheFactoryGivesTheH1TheSameNoiseOnEveryJoint) {
  const model::ModelPtr model = model::LoadModel(model::ResolveScene("push"));
  const int roll = model::RequireId(model.get(), mjOBJ_ACTUATOR, "left_hip_roll");
  const int pitch = model::RequireId(model.get(), mjOBJ_ACTUATOR, "left_hip_pitch");
  const auto scales = [&](double absolute) {
    const auto planner = mpc_server::MakePlanner(
        "sampling", model.get(), {{"noise_std", 0.05}, {"absolute_noise", absolute}});
    return dynamic_cast<const SamplingPlanner&>(*planner).noise_scales();
  };
  const std::vector<double> relative = scales(0);
  EXPECT_NEAR(relative[roll], 0.05 * 0.43, 1e-12);
  EXPECT_NEAR(relative[pitch], 0.05 * 0.5 * (2.53 + 3.14), 1e-12);
  EXPECT_EQ(scales(1), std::vector<double>(model->nu, 0.05));
  EXPECT_THROW(mpc_server::MakePlanner("sampling", model.get(), {{"absolute_noise", 0.5}}),
               std::invalid_argument);
}

}  // namespace
}  // namespace hbmpc::mpc_server::sampling
