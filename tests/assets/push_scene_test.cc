// The push scene's own parts: table, box, goal marker and the box_pos sensor.

#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include "tests/assets/scene_loader.h"

namespace hbmpc::assets {
namespace {

class AssetsPushScene : public testing::Test {
 protected:
  void SetUp() override {
    model_ = LoadScene("push");
    ASSERT_NE(model_, nullptr);
    data_ = AtHome(model_.get());
  }
  int Id(mjtObj type, const char* name) const {
    const int id = mj_name2id(model_.get(), type, name);
    EXPECT_GE(id, 0) << "missing " << mju_type2Str(type) << " " << name;
    return id;
  }
  Model model_;
  Data data_;
};

TEST_F(AssetsPushScene, BoxIsAFreeLightCubeStartingOnTheTable) {
  const mjModel* m = model_.get();
  const mjData* d = data_.get();
  const int box = Id(mjOBJ_BODY, "box");
  ASSERT_GE(box, 0);
  ASSERT_EQ(m->body_jntnum[box], 1);
  const int joint = m->body_jntadr[box];
  EXPECT_EQ(m->jnt_type[joint], mjJNT_FREE);
  EXPECT_EQ(m->jnt_qposadr[joint], 26);  // after the robot, as HumanoidBench lays it out
  EXPECT_NEAR(m->body_mass[box], 0.3, 1e-12);
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(m->body_inertia[3 * box + k], 0.001, 1e-12);
  const int geom = Id(mjOBJ_GEOM, "box_geom");
  EXPECT_EQ(m->geom_type[geom], mjGEOM_BOX);
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(m->geom_size[3 * geom + k], 0.1, 1e-12);
  const mjtNum expected_qpos[7] = {0.7, 0, 1, 1, 0, 0, 0};
  for (int k = 0; k < 7; ++k) EXPECT_NEAR(d->qpos[26 + k], expected_qpos[k], 1e-12);
}

TEST_F(AssetsPushScene, TableTopIsAtHumanoidBenchsHeight) {
  const mjModel* m = model_.get();
  const mjData* d = data_.get();
  const int table = Id(mjOBJ_BODY, "table");
  EXPECT_EQ(m->body_jntnum[table], 0);  // static
  const int top = Id(mjOBJ_GEOM, "table_top");
  const mjtNum* centre = d->geom_xpos + 3 * top;
  EXPECT_NEAR(centre[0], 0.9, 1e-12);
  EXPECT_NEAR(centre[1], 0.0, 1e-12);
  EXPECT_NEAR(centre[2], 0.85, 1e-12);
  EXPECT_NEAR(centre[2] + m->geom_size[3 * top + 2], 0.9, 1e-12);  // box bottom rests here
  EXPECT_NEAR(m->geom_size[3 * top + 0], 0.5, 1e-12);
  EXPECT_NEAR(m->geom_size[3 * top + 1], 1.0, 1e-12);
  // Four legs reach from the floor to the top: z from 0 to 0.8 in world.
  int legs = 0;
  for (int g = 0; g < m->ngeom; ++g) {
    if (m->geom_bodyid[g] != table || g == top) continue;
    ++legs;
    EXPECT_NEAR(d->geom_xpos[3 * g + 2] - m->geom_size[3 * g + 2], 0.0, 1e-12);
    EXPECT_NEAR(d->geom_xpos[3 * g + 2] + m->geom_size[3 * g + 2], 0.8, 1e-12);
  }
  EXPECT_EQ(legs, 4);
}

TEST_F(AssetsPushScene, TargetIsAContactFreeMocapMarkerAtAPlausibleGoal) {
  const mjModel* m = model_.get();
  const mjData* d = data_.get();
  const int target = Id(mjOBJ_BODY, "target");
  ASSERT_GE(target, 0);
  const int mocap = m->body_mocapid[target];
  ASSERT_GE(mocap, 0);
  ASSERT_EQ(m->body_geomnum[target], 1);
  const int marker = m->body_geomadr[target];
  EXPECT_EQ(m->geom_type[marker], mjGEOM_SPHERE);
  EXPECT_NEAR(m->geom_size[3 * marker], 0.05, 1e-12);
  EXPECT_EQ(m->geom_contype[marker], 0);
  EXPECT_EQ(m->geom_conaffinity[marker], 0);
  // Inside HumanoidBench's goal distribution: x in [0.7, 1.0], y in [-0.5, 0.5], z = 1.
  const mjtNum* goal = d->mocap_pos + 3 * mocap;
  EXPECT_GE(goal[0], 0.7);
  EXPECT_LE(goal[0], 1.0);
  EXPECT_GE(goal[1], -0.5);
  EXPECT_LE(goal[1], 0.5);
  EXPECT_NEAR(goal[2], 1.0, 1e-12);
}

TEST_F(AssetsPushScene, BoxPosSensorComesAfterTheRobotsAndTracksTheBox) {
  const mjModel* m = model_.get();
  mjData* d = data_.get();
  const int sensor = Id(mjOBJ_SENSOR, "box_pos");
  ASSERT_EQ(sensor, m->nsensor - 1);
  EXPECT_EQ(m->sensor_type[sensor], mjSENS_FRAMEPOS);
  EXPECT_EQ(m->sensor_dim[sensor], 3);
  d->qpos[26] = 0.95;
  d->qpos[27] = -0.2;
  mj_forward(m, d);
  const mjtNum* reading = d->sensordata + m->sensor_adr[sensor];
  EXPECT_NEAR(reading[0], 0.95, 1e-12);
  EXPECT_NEAR(reading[1], -0.2, 1e-12);
  EXPECT_NEAR(reading[2], 1.0, 1e-12);
}

TEST_F(AssetsPushScene, ComVelocityExcludesTheBox) {
  // The walk reward's com_velocity is the pelvis subtree; pushing the box must not change it.
  const mjModel* m = model_.get();
  mjData* d = data_.get();
  d->qvel[25] = 2.0;  // box x velocity
  mj_forward(m, d);
  const mjtNum* com_velocity =
      d->sensordata + m->sensor_adr[Id(mjOBJ_SENSOR, "pelvis_subtreelinvel")];
  EXPECT_NEAR(com_velocity[0], 0.0, 1e-12);
}

}  // namespace
}  // namespace hbmpc::assets
