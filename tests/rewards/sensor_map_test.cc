#include "rewards/sensor_map.h"

#include <gtest/gtest.h>

#include <stdexcept>
#include <string>

#include "model/model.h"
#include "tests/plan/test_models.h"

namespace hbmpc::rewards {
namespace {

// The addresses follow from assets/README.md's sensor table: head_pos, torso_zaxis and
// pelvis_subtreelinvel (3 each) fill 0–8, the 19 force sensors 9–27, left_hand_pos 28–30; the
// robot's sensors fill 82 values and push appends box_pos at 82.
TEST(SensorMapTest, StandSceneAddressesMatchTheSensorTable) {
  const model::ModelPtr m = model::LoadModel(model::ResolveScene("stand"));
  const SensorMap map = ResolveSensors(m.get(), TaskKind::kStand);
  EXPECT_EQ(map.head_pos, 0);
  EXPECT_EQ(map.torso_zaxis, 3);
  EXPECT_EQ(map.pelvis_subtreelinvel, 6);
  ASSERT_EQ(map.actuator_force.size(), 19u);
  for (int i = 0; i < 19; ++i) EXPECT_EQ(map.actuator_force[i], 9 + i) << "actuator " << i;
  EXPECT_EQ(map.left_hand_pos, 28);
  EXPECT_EQ(map.box_pos, kNotInModel);
  EXPECT_EQ(map.nsensordata, 82);
  EXPECT_EQ(map.nu, 19);
}

TEST(SensorMapTest, PushSceneResolvesTheBox) {
  const model::ModelPtr m = model::LoadModel(model::ResolveScene("push"));
  const SensorMap map = ResolveSensors(m.get(), TaskKind::kPush);
  EXPECT_EQ(map.box_pos, 82);
  EXPECT_EQ(map.left_hand_pos, 28);
  EXPECT_EQ(map.nsensordata, 85);
  EXPECT_EQ(map.box_qpos, 26);  // the box's free joint follows the robot's 26 qpos
  EXPECT_EQ(map.nq, 33);
}

TEST(SensorMapTest, PushOnTheStandSceneNamesTheMissingBox) {
  const model::ModelPtr m = model::LoadModel(model::ResolveScene("stand"));
  try {
    ResolveSensors(m.get(), TaskKind::kPush);
    FAIL() << "expected std::runtime_error";
  } catch (const std::runtime_error& error) {
    const std::string message = error.what();
    EXPECT_NE(message.find("missing sensor 'box_pos'"), std::string::npos) << message;
    EXPECT_NE(message.find("missing body 'box'"), std::string::npos) << message;
    EXPECT_EQ(message.find("left_hand_pos"), std::string::npos) << message;
  }
}

// A model whose sensors are wrong in every way the resolver checks: head_pos has the wrong type,
// torso_zaxis and pelvis_subtreelinvel are absent, a_force measures actuator b, b_force is absent.
TEST(SensorMapTest, ErrorNamesEveryMissingOrMismatchedSensor) {
  const plan::testing::ModelPtr m = plan::testing::LoadXmlString(R"(
<mujoco>
  <worldbody>
    <body name="link">
      <joint name="hinge" type="hinge"/>
      <geom size="0.1" mass="1"/>
      <site name="tip"/>
    </body>
  </worldbody>
  <actuator>
    <motor name="a" joint="hinge"/>
    <motor name="b" joint="hinge"/>
  </actuator>
  <sensor>
    <framezaxis name="head_pos" objtype="site" objname="tip"/>
    <actuatorfrc name="a_force" actuator="b"/>
  </sensor>
</mujoco>)");
  try {
    ResolveSensors(m.get(), TaskKind::kStand);
    FAIL() << "expected std::runtime_error";
  } catch (const std::runtime_error& error) {
    const std::string message = error.what();
    for (const char* expected :
         {"sensor 'head_pos' has type", "missing sensor 'torso_zaxis'",
          "missing sensor 'pelvis_subtreelinvel'", "sensor 'a_force' measures actuator 1",
          "missing sensor 'b_force'"}) {
      EXPECT_NE(message.find(expected), std::string::npos) << expected << " in:\n" << message;
    }
    // Push does not read these, so they must not be demanded for stand.
    EXPECT_EQ(message.find("box_pos"), std::string::npos) << message;
  }
}

// HumanoidBench reads the Push box from its free joint's qpos: a box on a hinge has no such qpos.
TEST(SensorMapTest, PushNeedsAFreeBox) {
  const plan::testing::ModelPtr m = plan::testing::LoadXmlString(R"(
<mujoco>
  <worldbody>
    <site name="left_hand"/>
    <body name="box">
      <joint name="hinge" type="hinge"/>
      <geom size="0.1" mass="1"/>
    </body>
  </worldbody>
  <sensor>
    <framepos name="left_hand_pos" objtype="site" objname="left_hand"/>
    <framepos name="box_pos" objtype="xbody" objname="box"/>
  </sensor>
</mujoco>)");
  try {
    ResolveSensors(m.get(), TaskKind::kPush);
    FAIL() << "expected std::runtime_error";
  } catch (const std::runtime_error& error) {
    const std::string message = error.what();
    EXPECT_NE(message.find("body 'box' must have exactly one joint, a free joint"),
              std::string::npos)
        << message;
  }
}

}  // namespace
}  // namespace hbmpc::rewards
