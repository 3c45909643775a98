// The compiled H1 (in every scene) against the facts: sizes, tree, inertials, joints, actuators.

#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include <cmath>
#include <string>

#include "tests/assets/h1_facts_table.h"
#include "tests/assets/scene_loader.h"

namespace hbmpc::assets {
namespace {

constexpr double kExact = 1e-9;  // for numbers MuJoCo copies from the XML unchanged

std::string Name(std::string_view view) { return std::string(view); }

class H1InScene : public testing::TestWithParam<std::string> {
 protected:
  void SetUp() override {
    model_ = LoadScene(GetParam());
    ASSERT_NE(model_, nullptr);
  }
  int Id(mjtObj type, std::string_view name) const {
    const int id = mj_name2id(model_.get(), type, Name(name).c_str());
    EXPECT_GE(id, 0) << "missing " << mju_type2Str(type) << " " << name;
    return id;
  }
  Model model_;
};

TEST_P(H1InScene, HasTheRobotsDimensions) {
  const mjModel* m = model_.get();
  const bool push = GetParam() == "push";
  EXPECT_EQ(m->nq, push ? 33 : 26);
  EXPECT_EQ(m->nv, push ? 31 : 25);
  EXPECT_EQ(m->nu, 19);
  EXPECT_EQ(m->njnt, push ? 21 : 20);
  EXPECT_EQ(m->nmocap, push ? 1 : 0);
  const int pelvis = Id(mjOBJ_BODY, "pelvis");
  const int free_base = Id(mjOBJ_JOINT, "free_base");
  ASSERT_GE(free_base, 0);
  EXPECT_EQ(m->jnt_type[free_base], mjJNT_FREE);
  EXPECT_EQ(m->jnt_bodyid[free_base], pelvis);
  EXPECT_EQ(m->jnt_qposadr[free_base], 0);
}

TEST_P(H1InScene, RobotMassIsTheSumOfTheFactInertials) {
  const mjModel* m = model_.get();
  const int pelvis = Id(mjOBJ_BODY, "pelvis");
  double robot_mass = 0;
  for (int b = 0; b < m->nbody; ++b) {
    // The robot is the tree rooted at the pelvis; this leaves out push's table and box.
    if (m->body_rootid[b] == pelvis) robot_mass += m->body_mass[b];
  }
  EXPECT_NEAR(robot_mass, 51.65, 0.05);
  EXPECT_NEAR(robot_mass, kRobotMass, 1e-4);
  EXPECT_NEAR(m->body_subtreemass[pelvis], kRobotMass, 1e-4);
}

TEST_P(H1InScene, BodyTreeAndInertialsEqualTheFacts) {
  const mjModel* m = model_.get();
  for (const BodyFact& fact : kBodies) {
    SCOPED_TRACE(Name(fact.name));
    const int body = Id(mjOBJ_BODY, fact.name);
    ASSERT_GE(body, 0);
    const int parent = fact.parent == "world" ? 0 : Id(mjOBJ_BODY, fact.parent);
    EXPECT_EQ(m->body_parentid[body], parent);
    EXPECT_NEAR(m->body_mass[body], fact.mass, kExact);
    // Normalised quaternions are compared; the facts round them to 6 digits.
    mjtNum quat[4], iquat[4];
    for (int k = 0; k < 4; ++k) {
      quat[k] = fact.quat[k];
      iquat[k] = fact.inertial_quat[k];
    }
    mju_normalize4(quat);
    mju_normalize4(iquat);
    for (int k = 0; k < 3; ++k) {
      if (fact.name != "pelvis") {
        EXPECT_NEAR(m->body_pos[3 * body + k], fact.pos[k], kExact);
      }
      EXPECT_NEAR(m->body_ipos[3 * body + k], fact.inertial_pos[k], kExact);
      EXPECT_NEAR(m->body_inertia[3 * body + k], fact.diaginertia[k], kExact);
    }
    for (int k = 0; k < 4; ++k) {
      EXPECT_NEAR(m->body_quat[4 * body + k], quat[k], 1e-9);
      EXPECT_NEAR(m->body_iquat[4 * body + k], iquat[k], 1e-9);
    }
  }
}

TEST_P(H1InScene, CollisionIsPrimitivesWithBoxFeetAndShoulderExcludes) {
  const mjModel* m = model_.get();
  const int pelvis = Id(mjOBJ_BODY, "pelvis");
  int colliding = 0;
  for (int g = 0; g < m->ngeom; ++g) {
    if (m->body_rootid[m->geom_bodyid[g]] != pelvis) continue;
    EXPECT_NE(m->geom_type[g], mjGEOM_MESH) << "geom " << g;
    const bool collides = m->geom_contype[g] != 0 || m->geom_conaffinity[g] != 0;
    // Colliding geoms live in group 3 and visuals in group 2, so viewers can toggle them.
    EXPECT_EQ(m->geom_group[g], collides ? 3 : 2) << "geom " << g;
    if (collides) {
      EXPECT_EQ(m->geom_contype[g], 1) << "geom " << g;
      EXPECT_EQ(m->geom_conaffinity[g], 1) << "geom " << g;
      ++colliding;
    }
  }
  // h1.md 2.3: pelvis 1, hip_yaw/roll/pitch, knee, ankle 5 per leg, torso 3, 3 per arm.
  EXPECT_EQ(colliding, 1 + 2 * 5 + 3 + 2 * 3);

  // The sole is the original's sole plate: x -0.10..0.20, y +-0.015, z -0.070..-0.059.
  for (const char* sole : {"left_foot_sole", "right_foot_sole"}) {
    SCOPED_TRACE(sole);
    const int g = Id(mjOBJ_GEOM, sole);
    ASSERT_GE(g, 0);
    EXPECT_EQ(m->geom_type[g], mjGEOM_BOX);
    const mjtNum* size = m->geom_size + 3 * g;
    const mjtNum* pos = m->geom_pos + 3 * g;
    EXPECT_NEAR(pos[0] - size[0], -0.100, 1e-9);
    EXPECT_NEAR(pos[0] + size[0], 0.200, 1e-9);
    EXPECT_NEAR(size[1], 0.015, 1e-9);
    EXPECT_NEAR(pos[2] - size[2], -0.070, 1e-9);
    EXPECT_NEAR(pos[2] + size[2], -0.059, 1e-9);
  }

  // 2.2.2 stores an exclude as ((body1 + 1) << 16) + body2 + 1.
  ASSERT_EQ(m->nexclude, 2);
  const int torso = Id(mjOBJ_BODY, "torso_link");
  for (int e = 0; e < 2; ++e) {
    const int body1 = (m->exclude_signature[e] >> 16) - 1;
    const int body2 = (m->exclude_signature[e] & 0xFFFF) - 1;
    const std::string other = mj_id2name(m, mjOBJ_BODY, body1 == torso ? body2 : body1);
    EXPECT_TRUE(body1 == torso || body2 == torso);
    EXPECT_TRUE(other == "left_shoulder_roll_link" || other == "right_shoulder_roll_link") << other;
  }
}

TEST_P(H1InScene, HingesEqualTheFacts) {
  const mjModel* m = model_.get();
  for (std::size_t i = 0; i < kHinges.size(); ++i) {
    const JointFact& fact = kHinges[i];
    SCOPED_TRACE(Name(fact.name));
    const int joint = Id(mjOBJ_JOINT, fact.name);
    ASSERT_GE(joint, 0);
    EXPECT_EQ(m->jnt_type[joint], mjJNT_HINGE);
    EXPECT_EQ(m->jnt_bodyid[joint], Id(mjOBJ_BODY, fact.body));
    EXPECT_EQ(m->jnt_qposadr[joint], 7 + static_cast<int>(i));  // the documented qpos layout
    EXPECT_EQ(m->jnt_limited[joint], 1);
    EXPECT_NEAR(m->jnt_range[2 * joint], fact.range[0], kExact);
    EXPECT_NEAR(m->jnt_range[2 * joint + 1], fact.range[1], kExact);
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(m->jnt_axis[3 * joint + k], fact.axis[k], kExact);
    const int dof = m->jnt_dofadr[joint];
    EXPECT_NEAR(m->dof_damping[dof], kJointDamping, kExact);
    EXPECT_NEAR(m->dof_armature[dof], kJointArmature, kExact);
    EXPECT_NEAR(m->dof_frictionloss[dof], 0.0, kExact);
  }
}

TEST_P(H1InScene, ActuatorsArePdServosWithTheFactGainsAndRanges) {
  const mjModel* m = model_.get();
  for (std::size_t i = 0; i < kActuators.size(); ++i) {
    const ActuatorFact& fact = kActuators[i];
    SCOPED_TRACE(Name(fact.name));
    const int actuator = Id(mjOBJ_ACTUATOR, fact.name);
    ASSERT_EQ(actuator, static_cast<int>(i)) << "actuator order differs from HumanoidBench's";
    EXPECT_EQ(m->actuator_trntype[actuator], mjTRN_JOINT);
    EXPECT_EQ(m->actuator_trnid[2 * actuator], Id(mjOBJ_JOINT, fact.name));
    EXPECT_NEAR(m->actuator_gear[6 * actuator], 1.0, kExact);
    EXPECT_EQ(m->actuator_dyntype[actuator], mjDYN_NONE);
    EXPECT_EQ(m->actuator_gaintype[actuator], mjGAIN_FIXED);
    EXPECT_EQ(m->actuator_biastype[actuator], mjBIAS_AFFINE);
    const mjtNum* gain = m->actuator_gainprm + mjNGAIN * actuator;
    const mjtNum* bias = m->actuator_biasprm + mjNBIAS * actuator;
    EXPECT_NEAR(gain[0], fact.kp, kExact);
    EXPECT_NEAR(bias[0], 0.0, kExact);
    EXPECT_NEAR(bias[1], -fact.kp, kExact);
    EXPECT_NEAR(bias[2], -fact.kv, kExact);
    EXPECT_EQ(m->actuator_ctrllimited[actuator], 1);
    EXPECT_EQ(m->actuator_forcelimited[actuator], 1);
    EXPECT_NEAR(m->actuator_ctrlrange[2 * actuator], fact.ctrlrange[0], kExact);
    EXPECT_NEAR(m->actuator_ctrlrange[2 * actuator + 1], fact.ctrlrange[1], kExact);
    EXPECT_NEAR(m->actuator_forcerange[2 * actuator], fact.forcerange[0], kExact);
    EXPECT_NEAR(m->actuator_forcerange[2 * actuator + 1], fact.forcerange[1], kExact);
  }
}

TEST_P(H1InScene, ActuatorForceIsClampedPd) {
  // Hand-worked at home (q_knee 0.8, q_ankle -0.4): knee ctrl 0.9 -> 300 * 0.1 = 30 N m; knee
  // velocity 1 rad/s adds -6; ankle ctrl 0.52 -> 40 * 0.92 = 36.8; knee ctrl 2.05 -> 375, clamped
  // to 300.
  const mjModel* m = model_.get();
  Data data = AtHome(m);
  mjData* d = data.get();
  const int knee = Id(mjOBJ_ACTUATOR, "left_knee");
  const int ankle = Id(mjOBJ_ACTUATOR, "left_ankle");
  const int knee_dof = m->jnt_dofadr[Id(mjOBJ_JOINT, "left_knee")];
  d->ctrl[knee] = 0.9;
  d->ctrl[ankle] = 0.52;
  mj_forward(m, d);
  EXPECT_NEAR(d->actuator_force[knee], 30.0, 1e-9);
  EXPECT_NEAR(d->actuator_force[ankle], 36.8, 1e-9);
  d->qvel[knee_dof] = 1.0;
  mj_forward(m, d);
  EXPECT_NEAR(d->actuator_force[knee], 24.0, 1e-9);
  d->qvel[knee_dof] = 0.0;
  d->ctrl[knee] = 2.05;
  mj_forward(m, d);
  EXPECT_NEAR(d->actuator_force[knee], 300.0, 1e-9);
}

TEST_P(H1InScene, HomeKeyframeIsHumanoidBenchQpos0) {
  const mjModel* m = model_.get();
  const int home = Id(mjOBJ_KEY, "home");
  ASSERT_GE(home, 0);
  for (int i = 0; i < 26; ++i) {
    EXPECT_NEAR(m->key_qpos[m->nq * home + i], kHomeQpos[i], kExact) << "qpos " << i;
  }
  // ctrl holds the pose, so a PD hold can start from the keyframe as it is.
  for (int i = 0; i < m->nu; ++i) {
    EXPECT_NEAR(m->key_ctrl[m->nu * home + i], kHomeQpos[7 + i], kExact) << "ctrl " << i;
  }
}

TEST_P(H1InScene, SimulationOptionsAreHumanoidBenchs) {
  const mjOption& opt = model_->opt;
  EXPECT_NEAR(opt.timestep, 0.002, kExact);
  EXPECT_EQ(opt.iterations, 100);
  EXPECT_EQ(opt.solver, mjSOL_NEWTON);
  EXPECT_EQ(opt.integrator, mjINT_EULER);
  EXPECT_EQ(opt.cone, mjCONE_PYRAMIDAL);
  EXPECT_NEAR(opt.gravity[2], -9.81, kExact);
}

INSTANTIATE_TEST_SUITE_P(Assets, H1InScene, testing::Values("stand", "walk", "push"),
                         SceneTestName);

}  // namespace
}  // namespace hbmpc::assets
