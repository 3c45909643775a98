#include "tests/mpc_server/rollout/point_mass.h"

namespace hbmpc::testing {
namespace {

constexpr char kPointMassXml[] = R"(
<mujoco model="point_mass">
  <option timestep="0.01"/>
  <worldbody>
    <body name="mass">
      <joint name="x" type="slide" axis="1 0 0" damping="1"/>
      <joint name="y" type="slide" axis="0 1 0" damping="1"/>
      <geom type="sphere" size="0.05" mass="1" contype="0" conaffinity="0"/>
      <site name="centre"/>
    </body>
  </worldbody>
  <actuator>
    <motor name="push_x" joint="x" ctrllimited="true" ctrlrange="-1 1"/>
    <motor name="push_y" joint="y" ctrllimited="true" ctrlrange="-1 1"/>
  </actuator>
  <sensor>
    <framepos objtype="site" objname="centre"/>
    <jointvel joint="x"/>
    <jointvel joint="y"/>
  </sensor>
</mujoco>
)";

}  // namespace

plan::testing::ModelPtr PointMassModel() { return plan::testing::LoadXmlString(kPointMassXml); }

PointMassCost::PointMassCost(double goal_x, double goal_y) : goal_{goal_x, goal_y} {
  const costs::Norm quadratic{costs::NormType::kQuadratic, 0, 0};
  SetTerms({{"position", 2, quadratic, 1.0},
            {"velocity", 2, quadratic, 0.1},
            {"control", 2, quadratic, 0.01}});
}

void PointMassCost::Residual(const mjModel* /*m*/, const costs::ResidualInputs& in,
                             double* residual) const {
  residual[0] = in.sensordata[0] - goal_[0];
  residual[1] = in.sensordata[1] - goal_[1];
  residual[2] = in.qvel[0];
  residual[3] = in.qvel[1];
  residual[4] = in.ctrl[0];
  residual[5] = in.ctrl[1];
}

}  // namespace hbmpc::testing
