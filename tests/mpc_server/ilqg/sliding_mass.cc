#include "tests/mpc_server/ilqg/sliding_mass.h"

#include <string>

namespace hbmpc::mpc_server::ilqg::testing {

plan::testing::ModelPtr SlidingMassModel(double control_limit, bool with_wall) {
  const std::string range = std::to_string(-control_limit) + " " + std::to_string(control_limit);
  const std::string wall =
      with_wall ? R"(<geom name="wall" type="box" pos="0.45 0 0" size="0.05 1 1"/>)" : "";
  const std::string collides = with_wall ? "1" : "0";
  return plan::testing::LoadXmlString(R"(
<mujoco model="sliding_mass">
  <option timestep="0.005"/>
  <worldbody>
    )" + wall + R"(
    <body name="mass">
      <joint name="x" type="slide" axis="1 0 0" damping="0.5"/>
      <joint name="y" type="slide" axis="0 1 0" damping="0.5"/>
      <geom type="sphere" size="0.05" mass="1" contype=")" +
                                      collides + R"(" conaffinity=")" + collides + R"("/>
      <site name="centre"/>
    </body>
  </worldbody>
  <actuator>
    <motor name="push_x" joint="x" ctrllimited="true" ctrlrange=")" +
                                      range + R"("/>
    <motor name="push_y" joint="y" ctrllimited="true" ctrlrange=")" +
                                      range + R"("/>
  </actuator>
  <sensor>
    <framepos objtype="site" objname="centre"/>
    <framelinvel objtype="site" objname="centre"/>
  </sensor>
</mujoco>
)");
}

SlidingMassCost::SlidingMassCost(double goal_x, double goal_y) : goal_{goal_x, goal_y} {
  SetTerms({{"position", 2, {costs::NormType::kSmoothAbs, 0.1, 0.0}, 1.0},
            {"velocity", 2, {costs::NormType::kQuadratic, 0.0, 0.0}, 0.1},
            {"control", 2, {costs::NormType::kQuadratic, 0.0, 0.0}, 0.01}});
}

void SlidingMassCost::Residual(const mjModel* /*m*/, const costs::ResidualInputs& in,
                               double* residual) const {
  residual[0] = in.sensordata[0] - goal_[0];
  residual[1] = in.sensordata[1] - goal_[1];
  residual[2] = in.sensordata[3];
  residual[3] = in.sensordata[4];
  residual[4] = in.ctrl[0];
  residual[5] = in.ctrl[1];
}

}  // namespace hbmpc::mpc_server::ilqg::testing
