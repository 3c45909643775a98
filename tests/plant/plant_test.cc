// plant/: every change has the effect MuJoCo will use on the compiled model, the planner's copy
// and the interface fingerprint stay as they were, draws are reproducible, bad values are named.

#include "plant/plant.h"

#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <set>
#include <string>
#include <vector>

#include "model/fingerprint.h"
#include "model/model.h"
#include "tests/plan/test_models.h"

namespace hbmpc::plant {
namespace {

model::ModelPtr Scene(const std::string& name) {
  return model::LoadModel(model::ResolveScene(name));
}

// Draw's value for friction in [0.4, 1.0) at seed 0, pinned so that a change of stream numbering
// or of the random library shows.
constexpr double kPinnedFrictionSeed0 = 0.55679230959994708;

bool SameBuffer(const mjModel* a, const mjModel* b) {
  return a->nbuffer == b->nbuffer && std::memcmp(a->buffer, b->buffer, a->nbuffer) == 0;
}

int Body(const mjModel* m, const char* name) { return model::RequireId(m, mjOBJ_BODY, name); }
int Actuator(const mjModel* m, const char* name) {
  return model::RequireId(m, mjOBJ_ACTUATOR, name);
}

// mj_forward at the `home` keyframe; the stand scene then has its 8 sole-floor contacts.
model::DataPtr AtHome(const mjModel* m) {
  model::DataPtr d = model::MakeData(m);
  mj_resetDataKeyframe(m, d.get(), 0);
  mj_forward(m, d.get());
  return d;
}

bool IsRobotGeom(const mjModel* m, int g) {
  return m->body_rootid[m->geom_bodyid[g]] == m->body_rootid[Body(m, "pelvis")];
}

// Throws PlantError whose message contains every one of `parts`.
template <class F>
void ExpectPlantError(F f, const std::vector<std::string>& parts) {
  try {
    f();
    ADD_FAILURE() << "no PlantError; wanted one containing " << parts.front();
  } catch (const PlantError& e) {
    const std::string what = e.what();
    for (const std::string& part : parts) {
      EXPECT_NE(what.find(part), std::string::npos) << "'" << part << "' not in: " << what;
    }
  }
}

TEST(ApplyPlant, DefaultSpecLeavesTheModelBitForBit) {
  for (const char* scene : {"stand", "push"}) {
    model::ModelPtr sim = Scene(scene);
    model::ModelPtr reference = Scene(scene);
    ASSERT_TRUE(SameBuffer(sim.get(), reference.get())) << scene;
    ApplyPlant(PlantSpec{}, sim.get());
    EXPECT_TRUE(SameBuffer(sim.get(), reference.get())) << scene;
  }
}

TEST(ApplyPlant, RobotFloorContactsTakeTheRequestedFriction) {
  for (double friction : {0.5, 0.3, 1.5}) {
    model::ModelPtr m = Scene("stand");
    model::ModelPtr unchanged = Scene("stand");
    PlantSpec spec;
    spec.friction = friction;
    ApplyPlant(spec, m.get());
    model::DataPtr d = AtHome(m.get());
    model::DataPtr d0 = AtHome(unchanged.get());
    ASSERT_EQ(d->ncon, 8);
    ASSERT_EQ(d0->ncon, 8);
    for (int i = 0; i < d->ncon; ++i) {
      const mjContact& c = d->contact[i];
      EXPECT_EQ(c.friction[0], friction) << "contact " << i;
      EXPECT_EQ(c.friction[1], friction) << "contact " << i;
      EXPECT_EQ(d0->contact[i].friction[0], 1.0);  // the scene's: the change is what did it
      // Priority takes the robot geom's parameters whole; they equal the mix they replace.
      EXPECT_EQ(c.dim, d0->contact[i].dim);
      for (int k = 0; k < mjNREF; ++k) EXPECT_EQ(c.solref[k], d0->contact[i].solref[k]);
      for (int k = 0; k < mjNIMP; ++k) EXPECT_EQ(c.solimp[k], d0->contact[i].solimp[k]);
      EXPECT_EQ(c.friction[2], d0->contact[i].friction[2]);
    }
    // Only the robot's colliding geoms changed; the floor keeps its own coefficient.
    const int floor = model::RequireId(m.get(), mjOBJ_GEOM, "floor");
    EXPECT_EQ(m->geom_friction[3 * floor], 1.0);
  }
}

// Puts the Push box against the torso (x 0.15: 0.05 to 0.25, the torso box reaches 0.073).
model::DataPtr BoxAgainstTorso(const mjModel* m) {
  model::DataPtr d = model::MakeData(m);
  mj_resetDataKeyframe(m, d.get(), 0);
  const int box_joint = model::RequireId(m, mjOBJ_JOINT, "box_free");
  double* q = d->qpos + m->jnt_qposadr[box_joint];
  q[0] = 0.15;
  q[1] = 0.0;
  q[2] = 1.2;
  mj_forward(m, d.get());
  return d;
}

struct ContactKinds {
  std::vector<double> robot_floor, robot_box, box_table;
};

void ClassifyInto(const mjModel* m, const mjData* d, ContactKinds& k) {
  const int box = Body(m, "box");
  const int table = Body(m, "table");
  const int floor = model::RequireId(m, mjOBJ_GEOM, "floor");
  for (int i = 0; i < d->ncon; ++i) {
    const mjContact& c = d->contact[i];
    const int b1 = m->geom_bodyid[c.geom1], b2 = m->geom_bodyid[c.geom2];
    const bool robot = IsRobotGeom(m, c.geom1) || IsRobotGeom(m, c.geom2);
    if (robot && (c.geom1 == floor || c.geom2 == floor)) k.robot_floor.push_back(c.friction[0]);
    if (robot && (b1 == box || b2 == box)) k.robot_box.push_back(c.friction[0]);
    if ((b1 == box && b2 == table) || (b1 == table && b2 == box)) {
      k.box_table.push_back(c.friction[0]);
    }
  }
}

// Contacts at home (robot-floor, box-table) and with the box against the torso (robot-box).
ContactKinds Classify(const mjModel* m) {
  ContactKinds k;
  ClassifyInto(m, AtHome(m).get(), k);
  ClassifyInto(m, BoxAgainstTorso(m).get(), k);
  return k;
}

void ExpectAll(const std::vector<double>& values, double expected, const char* what) {
  EXPECT_FALSE(values.empty()) << what << ": no such contact";
  for (double v : values) EXPECT_EQ(v, expected) << what;
}

TEST(ApplyPlant, FrictionDecidesRobotObjectContactsAndBoxFrictionTheBoxs) {
  {
    model::ModelPtr m = Scene("push");
    const ContactKinds before = Classify(m.get());
    ExpectAll(before.robot_box, 1.0, "robot-box, unchanged");
    ExpectAll(before.box_table, 1.0, "box-table, unchanged");
    PlantSpec spec;
    spec.friction = 0.4;
    ApplyPlant(spec, m.get());
    const ContactKinds after = Classify(m.get());
    ExpectAll(after.robot_floor, 0.4, "robot-floor");
    ExpectAll(after.robot_box, 0.4, "robot-box");
    ExpectAll(after.box_table, 1.0, "box-table: objects among themselves keep theirs");
  }
  {
    model::ModelPtr m = Scene("push");
    PlantSpec spec;
    spec.friction = 0.4;
    spec.push_box_friction = 0.2;
    ApplyPlant(spec, m.get());
    const ContactKinds k = Classify(m.get());
    ExpectAll(k.robot_box, 0.4, "robot-box: friction wins over the box's");
    ExpectAll(k.box_table, 0.2, "box-table");
  }
  {
    model::ModelPtr m = Scene("push");
    PlantSpec spec;
    spec.push_box_friction = 0.2;
    ApplyPlant(spec, m.get());
    const ContactKinds k = Classify(m.get());
    ExpectAll(k.robot_box, 0.2, "robot-box without friction: the box's");
    ExpectAll(k.box_table, 0.2, "box-table");
    ExpectAll(k.robot_floor, 1.0, "robot-floor untouched");
  }
}

// A free body named like the H1's root with an explicit inertial: mass 2, principal moments
// (0.1, 0.2, 0.3), principal axes rotated by `iquat`.
model::ModelPtr OneBody(const std::string& iquat) {
  return model::ModelPtr(plan::testing::LoadXmlString(R"(
<mujoco>
  <worldbody>
    <body name="pelvis" pos="0 0 1">
      <freejoint/>
      <inertial pos="0 0 0" quat=")" + iquat + R"(" mass="2" diaginertia="0.1 0.2 0.3"/>
      <geom type="sphere" size="0.1" mass="0"/>
    </body>
  </worldbody>
</mujoco>)")
                             .release());
}

// The body's inertia about its COM in the body frame, R(iquat) diag(inertia) R(iquat)^T.
std::array<double, 9> BodyFrameInertia(const mjModel* m, int b) {
  mjtNum rot[9];
  mju_quat2Mat(rot, m->body_iquat + 4 * b);
  std::array<double, 9> full{};
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      for (int k = 0; k < 3; ++k) {
        full[3 * i + j] += rot[3 * i + k] * m->body_inertia[3 * b + k] * rot[3 * j + k];
      }
    }
  }
  return full;
}

void ExpectInertia(const mjModel* m, int b, const std::array<double, 9>& expected) {
  const std::array<double, 9> full = BodyFrameInertia(m, b);
  for (int i = 0; i < 9; ++i) EXPECT_NEAR(full[i], expected[i], 1e-12) << "entry " << i;
  const double n = mju_norm(m->body_iquat + 4 * b, 4);
  EXPECT_NEAR(n, 1.0, 1e-12);
}

TEST(ApplyPlant, PayloadOnAnAxisCombinesMassComAndInertia) {
  // m0 = 2 at 0, 1 kg at (0, 0.3, 0), principal axes turned 90 degrees about z (body-frame
  // inertia diag(0.2, 0.1, 0.3)). COM (0, 0.1, 0); d0 = (0, -0.1, 0), dp = (0, 0.2, 0):
  //   Ixx = 0.2 + 2 * 0.01 + 1 * 0.04 = 0.26, Iyy = 0.1, Izz = 0.3 + 0.02 + 0.04 = 0.36.
  model::ModelPtr m = OneBody("0.7071067811865476 0 0 0.7071067811865476");
  PlantSpec spec;
  spec.payload = Payload{"pelvis", 1.0, {0.0, 0.3, 0.0}};
  ApplyPlant(spec, m.get());
  const int b = Body(m.get(), "pelvis");
  EXPECT_DOUBLE_EQ(m->body_mass[b], 3.0);
  EXPECT_NEAR(m->body_ipos[3 * b + 0], 0.0, 1e-15);
  EXPECT_NEAR(m->body_ipos[3 * b + 1], 0.1, 1e-15);
  EXPECT_NEAR(m->body_ipos[3 * b + 2], 0.0, 1e-15);
  ExpectInertia(m.get(), b, {0.26, 0, 0, 0, 0.1, 0, 0, 0, 0.36});
  EXPECT_NEAR(m->body_subtreemass[0], 3.0, 1e-12);  // mj_setConst ran
}

TEST(ApplyPlant, PayloadOffAxisIsReDiagonalised) {
  // m0 = 2 at 0 with diag(0.1, 0.2, 0.3), 1 kg at (0.3, 0.3, 0): COM (0.1, 0.1, 0),
  // d0 = (-0.1, -0.1, 0), |d0|^2 = 0.02; dp = (0.2, 0.2, 0), |dp|^2 = 0.08:
  //   Ixx = 0.1 + 2 (0.02 - 0.01) + (0.08 - 0.04) = 0.16, Iyy = 0.26, Izz = 0.3 + 0.04 + 0.08 =
  //   0.42 Ixy = 2 (-0.01) + (-0.04) = -0.06; principal moments 0.21 -+ sqrt(0.05^2 + 0.06^2),
  //   0.42.
  model::ModelPtr m = OneBody("1 0 0 0");
  PlantSpec spec;
  spec.payload = Payload{"pelvis", 1.0, {0.3, 0.3, 0.0}};
  ApplyPlant(spec, m.get());
  const int b = Body(m.get(), "pelvis");
  EXPECT_DOUBLE_EQ(m->body_mass[b], 3.0);
  EXPECT_NEAR(m->body_ipos[3 * b + 0], 0.1, 1e-15);
  EXPECT_NEAR(m->body_ipos[3 * b + 1], 0.1, 1e-15);
  ExpectInertia(m.get(), b, {0.16, -0.06, 0, -0.06, 0.26, 0, 0, 0, 0.42});
  std::vector<double> moments(m->body_inertia + 3 * b, m->body_inertia + 3 * b + 3);
  std::sort(moments.begin(), moments.end());
  const double r = std::sqrt(0.05 * 0.05 + 0.06 * 0.06);
  EXPECT_NEAR(moments[0], 0.21 - r, 1e-12);
  EXPECT_NEAR(moments[1], 0.21 + r, 1e-12);
  EXPECT_NEAR(moments[2], 0.42, 1e-12);
}

TEST(ApplyPlant, PayloadOnTheH1TorsoAddsToTheWholeBody) {
  model::ModelPtr m = Scene("stand");
  model::ModelPtr unchanged = Scene("stand");
  const int torso = Body(m.get(), "torso_link");
  const double torso_mass = m->body_mass[torso];
  const double robot_mass = unchanged->body_subtreemass[1];
  EXPECT_NEAR(robot_mass, 51.6499, 1e-4);  // h1.md's total
  PlantSpec spec;
  spec.payload = Payload{"torso_link", 5.0, {0.0, 0.0, 0.3}};
  ApplyPlant(spec, m.get());
  EXPECT_NEAR(m->body_mass[torso], torso_mass + 5.0, 1e-12);
  EXPECT_NEAR(m->body_subtreemass[Body(m.get(), "pelvis")], robot_mass + 5.0, 1e-12);
  // The whole-body COM moves towards the payload: mj_forward's subtree_com.
  const double z0 = AtHome(unchanged.get())->subtree_com[3 * 1 + 2];
  model::DataPtr d = AtHome(m.get());
  // torso_link's frame is aligned with the world's at home (its joint at 0 on an upright pelvis).
  const double expected =
      (robot_mass * z0 + 5.0 * (d->xpos[3 * torso + 2] + 0.3)) / (robot_mass + 5.0);
  EXPECT_NEAR(d->subtree_com[3 * 1 + 2], expected, 1e-12);
}

TEST(ApplyPlant, MassScaleScalesEveryRobotBodyAndNothingElse) {
  model::ModelPtr m = Scene("push");
  model::ModelPtr unchanged = Scene("push");
  PlantSpec spec;
  spec.mass_scale = 1.1;
  ApplyPlant(spec, m.get());
  const int pelvis = Body(m.get(), "pelvis");
  EXPECT_NEAR(m->body_subtreemass[pelvis], unchanged->body_subtreemass[pelvis] * 1.1, 1e-12);
  for (int b = 1; b < m->nbody; ++b) {
    const bool robot = m->body_rootid[b] == pelvis;
    const double factor = robot ? 1.1 : 1.0;
    EXPECT_DOUBLE_EQ(m->body_mass[b], unchanged->body_mass[b] * factor) << b;
    for (int i = 0; i < 3; ++i) {
      EXPECT_DOUBLE_EQ(m->body_inertia[3 * b + i], unchanged->body_inertia[3 * b + i] * factor);
    }
  }
  EXPECT_EQ(m->body_mass[Body(m.get(), "box")], 0.3);
}

TEST(ApplyPlant, ServoGainAndBiasScaleTogetherPerGroup) {
  model::ModelPtr m = Scene("stand");
  model::ModelPtr unchanged = Scene("stand");
  PlantSpec spec;
  spec.servo_gain_scale = {{"hips", 0.85}, {"knees", 0.85}};
  ApplyPlant(spec, m.get());
  const int knee = Actuator(m.get(), "left_knee");
  const int hip = Actuator(m.get(), "right_hip_pitch");
  const int ankle = Actuator(m.get(), "left_ankle");
  // h1.md's lab measurement: 200 -> 170, 300 -> 255.
  EXPECT_DOUBLE_EQ(m->actuator_gainprm[mjNGAIN * knee], 255.0);
  EXPECT_DOUBLE_EQ(m->actuator_biasprm[mjNBIAS * knee + 1], -255.0);
  EXPECT_DOUBLE_EQ(m->actuator_biasprm[mjNBIAS * knee + 2], -6.0 * 0.85);
  EXPECT_DOUBLE_EQ(m->actuator_gainprm[mjNGAIN * hip], 170.0);
  EXPECT_EQ(m->actuator_gainprm[mjNGAIN * ankle], 40.0);
  EXPECT_EQ(m->actuator_forcerange[2 * knee + 1], 300.0);  // the drive's limit stays

  // The force MuJoCo computes: kp (ctrl - q) - kv qdot, 0.85 of the unchanged servo's.
  auto force = [&](const mjModel* model, int a) {
    model::DataPtr d = model::MakeData(model);
    mj_resetDataKeyframe(model, d.get(), 0);
    d->ctrl[a] += 0.1;
    d->qvel[model->jnt_dofadr[model->actuator_trnid[2 * a]]] = 0.5;
    mj_forward(model, d.get());
    return d->actuator_force[a];
  };
  EXPECT_NEAR(force(m.get(), knee), 0.85 * force(unchanged.get(), knee), 1e-9);
  EXPECT_NEAR(force(unchanged.get(), knee), 300 * 0.1 - 6 * 0.5, 1e-9);
  EXPECT_EQ(force(m.get(), ankle), force(unchanged.get(), ankle));
}

TEST(ApplyPlant, ServoGroupAllScalesEveryActuator) {
  model::ModelPtr m = Scene("stand");
  model::ModelPtr unchanged = Scene("stand");
  PlantSpec spec;
  spec.servo_gain_scale = {{"all", 1.2}};
  ApplyPlant(spec, m.get());
  for (int a = 0; a < m->nu; ++a) {
    EXPECT_DOUBLE_EQ(m->actuator_gainprm[mjNGAIN * a],
                     1.2 * unchanged->actuator_gainprm[mjNGAIN * a]);
  }
}

TEST(ServoGroups, CoverTheH1sActuatorsAsDocumented) {
  model::ModelPtr m = Scene("stand");
  std::set<std::string> legs_arms_torso;
  for (const char* g : {"legs", "arms", "torso"}) {
    for (const std::string& a : ServoGroupActuators(g)) {
      EXPECT_GE(mj_name2id(m.get(), mjOBJ_ACTUATOR, a.c_str()), 0) << a;
      EXPECT_TRUE(legs_arms_torso.insert(a).second) << a << " in two of legs, arms, torso";
    }
  }
  EXPECT_EQ(static_cast<int>(legs_arms_torso.size()), m->nu);
  EXPECT_EQ(ServoGroupActuators("hips").size() + ServoGroupActuators("knees").size() +
                ServoGroupActuators("ankles").size(),
            ServoGroupActuators("legs").size());
}

TEST(ApplyPlant, DampingAndArmatureScaleTheRobotsDofs) {
  model::ModelPtr m = Scene("push");
  model::ModelPtr unchanged = Scene("push");
  PlantSpec spec;
  spec.joint_damping_scale = 2.0;
  spec.armature_scale = 1.5;
  ApplyPlant(spec, m.get());
  const int pelvis = Body(m.get(), "pelvis");
  int hinges = 0;
  for (int dof = 0; dof < m->nv; ++dof) {
    const bool robot = m->body_rootid[m->dof_bodyid[dof]] == pelvis;
    EXPECT_EQ(m->dof_damping[dof], unchanged->dof_damping[dof] * (robot ? 2.0 : 1.0));
    EXPECT_EQ(m->dof_armature[dof], unchanged->dof_armature[dof] * (robot ? 1.5 : 1.0));
    if (robot && unchanged->dof_armature[dof] > 0) ++hinges;
  }
  EXPECT_EQ(hinges, 19);
  // The mass matrix MuJoCo factors carries the armature on its diagonal: +0.05 per hinge.
  model::DataPtr d = AtHome(m.get());
  model::DataPtr d0 = AtHome(unchanged.get());
  const int knee_dof = m->jnt_dofadr[model::RequireId(m.get(), mjOBJ_JOINT, "left_knee")];
  EXPECT_NEAR(d->qM[m->dof_Madr[knee_dof]] - d0->qM[m->dof_Madr[knee_dof]], 0.05, 1e-12);
  // mj_setConst ran: the dof's invweight0 (contact softness scale) follows the new armature.
  EXPECT_LT(m->dof_invweight0[knee_dof], unchanged->dof_invweight0[knee_dof]);
}

TEST(ApplyPlant, PushBoxMassAndItsInertia) {
  model::ModelPtr m = Scene("push");
  PlantSpec spec;
  spec.push_box_mass = 0.6;
  ApplyPlant(spec, m.get());
  const int box = Body(m.get(), "box");
  EXPECT_EQ(m->body_mass[box], 0.6);
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(m->body_inertia[3 * box + i], 0.002, 1e-15);
  EXPECT_NEAR(m->body_subtreemass[box], 0.6, 1e-15);
}

TEST(ApplyPlant, NeitherTheFingerprintNorThePlannersCopyChange) {
  model::ModelPtr sim = Scene("push");
  model::ModelPtr planner = Scene("push");  // the planner's own load of the same scene
  model::ModelPtr reference = Scene("push");
  const int64_t fingerprint = model::InterfaceFingerprint(sim.get());
  PlantSpec spec;
  spec.friction = 0.5;
  spec.payload = Payload{"torso_link", 3.0, {0.05, 0.0, 0.2}};
  spec.mass_scale = 0.95;
  spec.servo_gain_scale = {{"legs", 0.9}, {"arms", 1.1}, {"torso", 0.8}};
  spec.joint_damping_scale = 1.5;
  spec.armature_scale = 2.0;
  spec.push_box_mass = 0.5;
  spec.push_box_friction = 0.3;
  ApplyPlant(spec, sim.get());
  EXPECT_FALSE(SameBuffer(sim.get(), reference.get()));
  EXPECT_EQ(model::InterfaceFingerprint(sim.get()), fingerprint);
  EXPECT_EQ(model::InterfaceFingerprint(planner.get()), fingerprint);
  EXPECT_TRUE(SameBuffer(planner.get(), reference.get()));
}

TEST(ApplyPlant, TheChangedPlantSimulatesCleanly) {
  // Every key at once on the push scene, 1 s holding the home pose: no MuJoCo warning, finite.
  model::ModelPtr m = Scene("push");
  PlantSpec spec;
  spec.friction = 0.5;
  spec.payload = Payload{"torso_link", 5.0, {0.0, 0.0, 0.3}};
  spec.mass_scale = 1.05;
  spec.servo_gain_scale = {{"legs", 0.85}};
  spec.joint_damping_scale = 2.0;
  spec.armature_scale = 1.5;
  spec.push_box_mass = 0.6;
  spec.push_box_friction = 0.3;
  ApplyPlant(spec, m.get());
  model::DataPtr d = AtHome(m.get());
  for (int step = 0; step < 500; ++step) mj_step(m.get(), d.get());
  for (int w = 0; w < mjNWARNING; ++w) EXPECT_EQ(d->warning[w].number, 0) << "warning " << w;
  for (int i = 0; i < m->nq; ++i) ASSERT_TRUE(std::isfinite(d->qpos[i])) << i;
  EXPECT_GT(d->qpos[2], 0.5);  // the pelvis has not fallen through the floor
}

TEST(ApplyPlantTo, EachEpisodeStartsFromTheShippedScene) {
  model::ModelPtr shipped = Scene("push");
  model::ModelPtr sim = Scene("push");
  const mjModel* address = sim.get();
  PlantSpec first;
  first.mass_scale = 1.2;
  first.friction = 0.4;
  ApplyPlantTo(first, shipped.get(), sim.get());
  EXPECT_FALSE(SameBuffer(sim.get(), shipped.get()));
  PlantSpec second;
  second.push_box_mass = 0.5;
  ApplyPlantTo(second, shipped.get(), sim.get());
  model::ModelPtr fresh = Scene("push");
  ApplyPlant(second, fresh.get());
  EXPECT_TRUE(SameBuffer(sim.get(), fresh.get()));  // nothing of the first episode's plant left
  ApplyPlantTo(PlantSpec{}, shipped.get(), sim.get());
  EXPECT_TRUE(SameBuffer(sim.get(), shipped.get()));
  EXPECT_EQ(sim.get(), address);

  PlantSpec bad;
  bad.payload = Payload{"box", 1.0, {}};
  ApplyPlantTo(first, shipped.get(), sim.get());
  model::ModelPtr before = Scene("push");
  ApplyPlant(first, before.get());
  ExpectPlantError([&] { ApplyPlantTo(bad, shipped.get(), sim.get()); }, {"plant.payload.body"});
  EXPECT_TRUE(SameBuffer(sim.get(), before.get()));  // left as it was
  model::ModelPtr stand = Scene("stand");
  ExpectPlantError([&] { ApplyPlantTo(PlantSpec{}, stand.get(), sim.get()); },
                   {"not loads of the same scene"});
}

TEST(ApplyPlant, BadSpecChangesNothing) {
  model::ModelPtr m = Scene("stand");
  model::ModelPtr reference = Scene("stand");
  PlantSpec spec;
  spec.friction = 0.5;
  spec.push_box_mass = 1.0;  // the stand scene has no box
  ExpectPlantError([&] { ApplyPlant(spec, m.get()); }, {"plant.push_box_mass", "'box'"});
  EXPECT_TRUE(SameBuffer(m.get(), reference.get()));
}

TEST(ValidatePlantSpec, EveryBadValueNamesItsKeyAndTheRange) {
  auto bad = [](auto edit, const std::vector<std::string>& parts) {
    PlantSpec s;
    edit(s);
    ExpectPlantError([&] { ValidatePlantSpec(s); }, parts);
  };
  bad([](PlantSpec& s) { s.friction = -0.1; }, {"plant.friction", "-0.1", "[1e-05, inf)"});
  bad([](PlantSpec& s) { s.friction = 0.0; }, {"plant.friction", "allowed"});
  bad([](PlantSpec& s) { s.friction = NAN; }, {"plant.friction", "allowed"});
  bad(
      [](PlantSpec& s) {
        s.payload = Payload{"torso_link", -1.0, {}};
      },
      {"plant.payload.mass", "[0, inf)"});
  bad([](PlantSpec& s) { s.payload = Payload{"", 1.0, {}}; }, {"plant.payload.body", "missing"});
  bad(
      [](PlantSpec& s) {
        s.payload = Payload{"torso_link", 1.0, {0, INFINITY, 0}};
      },
      {"plant.payload.pos", "finite"});
  bad([](PlantSpec& s) { s.mass_scale = 0.0; }, {"plant.mass_scale", "(0, inf)"});
  bad([](PlantSpec& s) { s.mass_scale = -2.0; }, {"plant.mass_scale", "(0, inf)"});
  bad([](PlantSpec& s) { s.joint_damping_scale = 0.0; }, {"plant.joint_damping_scale", "(0, inf)"});
  bad([](PlantSpec& s) { s.armature_scale = 0.0; }, {"plant.armature_scale", "(0, inf)"});
  bad(
      [](PlantSpec& s) {
        s.servo_gain_scale = {{"legs", 0.0}};
      },
      {"plant.servo_gain_scale.legs", "(0, inf)"});
  bad(
      [](PlantSpec& s) {
        s.servo_gain_scale = {{"wings", 1.0}};
      },
      {"plant.servo_gain_scale", "'wings'", "all, legs, hips, knees, ankles, torso, arms"});
  bad(
      [](PlantSpec& s) {
        s.servo_gain_scale = {{"legs", 0.9}, {"knees", 0.8}};
      },
      {"plant.servo_gain_scale", "'knees'", "'legs'", "disjoint"});
  bad(
      [](PlantSpec& s) {
        s.servo_gain_scale = {{"all", 0.9}, {"arms", 0.8}};
      },
      {"plant.servo_gain_scale", "'all'"});
  bad([](PlantSpec& s) { s.push_box_mass = 0.0; }, {"plant.push_box_mass", "(0, inf)"});
  bad([](PlantSpec& s) { s.push_box_friction = -1.0; }, {"plant.push_box_friction", "allowed"});
}

TEST(ValidatePlantSpec, ModelChecksNameTheKey) {
  model::ModelPtr push = Scene("push");
  PlantSpec s;
  s.payload = Payload{"no_such_body", 1.0, {}};
  ExpectPlantError([&] { ValidatePlantSpec(s, push.get()); },
                   {"plant.payload.body", "'no_such_body'", "torso_link", "pelvis"});
  s.payload = Payload{"box", 1.0, {}};  // a body, but not the robot's
  ExpectPlantError([&] { ValidatePlantSpec(s, push.get()); }, {"plant.payload.body", "'box'"});
  PlantSpec box_friction;
  box_friction.push_box_friction = 0.5;
  ExpectPlantError([&] { ValidatePlantSpec(box_friction, Scene("walk").get()); },
                   {"plant.push_box_friction", "push scene"});
  PlantSpec on_other_model;
  on_other_model.friction = 0.5;
  ExpectPlantError([&] { ValidatePlantSpec(on_other_model, plan::testing::ArmModel().get()); },
                   {"'pelvis'"});
  PlantSpec servos;
  servos.servo_gain_scale = {{"legs", 0.9}};
  ExpectPlantError([&] { ValidatePlantSpec(servos, OneBody("1 0 0 0").get()); },
                   {"plant.servo_gain_scale.legs", "no actuator 'left_hip_yaw'"});
}

TEST(Draw, ReproduciblePerSeedAndWithinRange) {
  PlantRandomization r;
  r.friction = Range{0.4, 1.0};
  r.mass_scale = Range{0.9, 1.1};
  r.servo_gain_scale = {{"legs", {0.8, 1.0}}, {"arms", {0.9, 1.1}}};
  r.payload_body = "torso_link";
  r.payload_mass = Range{0.0, 5.0};
  r.payload_pos = std::array<Range, 3>{Range{-0.1, 0.1}, Range{0, 0}, Range{0.2, 0.3}};
  r.push_box_mass = Range{0.2, 0.4};
  double friction_sum = 0;
  std::set<double> distinct;
  constexpr int kSeeds = 2000;
  for (uint64_t seed = 0; seed < kSeeds; ++seed) {
    const PlantSpec a = Draw(r, seed);
    const PlantSpec b = Draw(r, seed);
    EXPECT_EQ(Describe(a), Describe(b));
    ASSERT_TRUE(a.friction && a.payload && a.push_box_mass);
    EXPECT_GE(*a.friction, 0.4);
    EXPECT_LT(*a.friction, 1.0);
    EXPECT_GE(a.mass_scale, 0.9);
    EXPECT_LT(a.mass_scale, 1.1);
    EXPECT_GE(a.servo_gain_scale.at("legs"), 0.8);
    EXPECT_LT(a.servo_gain_scale.at("legs"), 1.0);
    EXPECT_GE(a.servo_gain_scale.at("arms"), 0.9);
    EXPECT_EQ(a.payload->body, "torso_link");
    EXPECT_GE(a.payload->mass, 0.0);
    EXPECT_LT(a.payload->mass, 5.0);
    EXPECT_EQ(a.payload->pos[1], 0.0);  // lo == hi gives exactly lo
    EXPECT_GE(a.payload->pos[2], 0.2);
    EXPECT_LT(a.payload->pos[2], 0.3);
    EXPECT_EQ(a.joint_damping_scale, 1.0);  // no range: the base's
    EXPECT_FALSE(a.push_box_friction);
    friction_sum += *a.friction;
    distinct.insert(*a.friction);
  }
  EXPECT_EQ(distinct.size(), static_cast<size_t>(kSeeds));
  // Uniform: the mean of 2000 draws is within 4 standard errors (0.6/sqrt(12*2000) = 0.0039).
  EXPECT_NEAR(friction_sum / kSeeds, 0.7, 0.016);
}

TEST(Draw, EachKeyHasItsOwnStream) {
  PlantRandomization one;
  one.friction = Range{0.4, 1.0};
  PlantRandomization more = one;
  more.mass_scale = Range{0.9, 1.1};
  more.servo_gain_scale = {{"knees", {0.5, 1.0}}};
  for (uint64_t seed : {0u, 1u, 42u}) {
    EXPECT_EQ(*Draw(one, seed).friction, *Draw(more, seed).friction);
    EXPECT_NE(Draw(more, seed).mass_scale, Draw(more, seed + 1).mass_scale);
  }
  // Platform-identical values, pinned (mt19937_64 and the derivation are fully specified).
  EXPECT_EQ(*Draw(one, 0).friction, kPinnedFrictionSeed0);
}

TEST(Draw, KeepsTheBaseWhereNoRangeIsGiven) {
  PlantSpec base;
  base.joint_damping_scale = 2.0;
  base.friction = 0.9;
  PlantRandomization r;
  r.friction = Range{0.5, 0.5};
  const PlantSpec s = Draw(r, 3, base);
  EXPECT_EQ(*s.friction, 0.5);
  EXPECT_EQ(s.joint_damping_scale, 2.0);
}

TEST(ValidatePlantRandomization, BadRangesNameTheKey) {
  auto bad = [](auto edit, const std::vector<std::string>& parts) {
    PlantRandomization r;
    edit(r);
    ExpectPlantError([&] { ValidatePlantRandomization(r); }, parts);
    ExpectPlantError([&] { Draw(r, 0); }, parts);
  };
  bad(
      [](PlantRandomization& r) {
        r.friction = Range{0.9, 0.5};
      },
      {"plant_randomization.friction", "lo must be <= hi"});
  bad(
      [](PlantRandomization& r) {
        r.friction = Range{-0.1, 0.5};
      },
      {"plant_randomization.friction", "[1e-05, inf)"});
  bad(
      [](PlantRandomization& r) {
        r.mass_scale = Range{0.0, 1.0};
      },
      {"plant_randomization.mass_scale", "(0, inf)"});
  bad(
      [](PlantRandomization& r) {
        r.payload_mass = Range{0.0, 1.0};
      },
      {"plant_randomization.payload.body", "missing"});
  bad([](PlantRandomization& r) { r.payload_body = "torso_link"; },
      {"plant_randomization.payload.mass", "missing"});
  bad(
      [](PlantRandomization& r) {
        r.servo_gain_scale = {{"legs", {1, 1}}, {"hips", {1, 1}}};
      },
      {"plant_randomization.servo_gain_scale", "disjoint"});
  bad(
      [](PlantRandomization& r) {
        r.servo_gain_scale = {{"fins", {1, 1}}};
      },
      {"plant_randomization.servo_gain_scale", "'fins'"});
  bad(
      [](PlantRandomization& r) {
        r.push_box_friction = Range{0.5, 0.2};
      },
      {"plant_randomization.push_box_friction", "lo must be <= hi"});
}

TEST(Describe, ListsEveryValue) {
  const nlohmann::json none = Describe(PlantSpec{});
  EXPECT_EQ(
      none.dump(),
      R"({"armature_scale":1.0,"friction":null,"joint_damping_scale":1.0,"mass_scale":1.0,)"
      R"("payload":null,"push_box_friction":null,"push_box_mass":null,"servo_gain_scale":{}})");
  PlantSpec s;
  s.friction = 0.5;
  s.payload = Payload{"torso_link", 5.0, {0.0, 0.0, 0.3}};
  s.servo_gain_scale = {{"legs", 0.85}};
  s.push_box_mass = 0.6;
  const nlohmann::json j = Describe(s);
  EXPECT_EQ(j["friction"], 0.5);
  EXPECT_EQ(j["payload"]["body"], "torso_link");
  EXPECT_EQ(j["payload"]["mass"], 5.0);
  EXPECT_EQ(j["payload"]["pos"], nlohmann::json::array({0.0, 0.0, 0.3}));
  EXPECT_EQ(j["servo_gain_scale"]["legs"], 0.85);
  EXPECT_EQ(j["push_box_mass"], 0.6);
  PlantRandomization r;
  r.friction = Range{0.4, 1.0};
  EXPECT_EQ(Describe(r)["friction"], nlohmann::json::array({0.4, 1.0}));
  EXPECT_TRUE(Describe(r)["mass_scale"].is_null());
}

TEST(FromJson, ReadsWhatDescribeWrites) {
  PlantSpec s;
  s.friction = 0.5;
  s.payload = Payload{"torso_link", 5.0, {0.0, 0.01, 0.3}};
  s.mass_scale = 1.1;
  s.servo_gain_scale = {{"legs", 0.85}, {"arms", 1.2}};
  s.joint_damping_scale = 2.0;
  s.armature_scale = 0.5;
  s.push_box_mass = 0.6;
  s.push_box_friction = 0.3;
  EXPECT_EQ(Describe(PlantSpecFromJson(Describe(s))), Describe(s));
  EXPECT_TRUE(PlantSpecFromJson(Describe(PlantSpec{})).IsDefault());
  EXPECT_TRUE(PlantSpecFromJson(nlohmann::json::object()).IsDefault());
  const PlantSpec all = PlantSpecFromJson(nlohmann::json::parse(R"({"servo_gain_scale": 0.9})"));
  EXPECT_EQ(all.servo_gain_scale.at("all"), 0.9);

  PlantRandomization r;
  r.friction = Range{0.4, 1.0};
  r.payload_body = "torso_link";
  r.payload_mass = Range{0, 5};
  r.payload_pos = std::array<Range, 3>{Range{-0.1, 0.1}, Range{0, 0}, Range{0.2, 0.3}};
  r.servo_gain_scale = {{"knees", {0.8, 1.0}}};
  r.push_box_friction = Range{0.2, 0.5};
  EXPECT_EQ(Describe(PlantRandomizationFromJson(Describe(r))), Describe(r));
  EXPECT_TRUE(PlantRandomizationFromJson(Describe(PlantRandomization{})).IsEmpty());
}

TEST(FromJson, BadInputsNameTheKey) {
  auto expect = [](auto read, const char* text, const std::vector<std::string>& parts) {
    ExpectPlantError([&] { read(nlohmann::json::parse(text)); }, parts);
  };
  auto spec = [](const nlohmann::json& j) { PlantSpecFromJson(j); };
  auto ranges = [](const nlohmann::json& j) { PlantRandomizationFromJson(j); };
  expect(spec, R"({"frictoin": 0.5})", {"plant.frictoin", "unknown key", "friction, payload"});
  expect(spec, R"({"friction": "low"})", {"plant.friction", "expected a number"});
  expect(spec, R"({"friction": -1})", {"plant.friction", "[1e-05, inf)"});
  expect(spec, R"({"payload": {"mass": 5}})", {"plant.payload.body", "missing"});
  expect(spec, R"({"payload": {"body": "torso_link", "mass": 5, "pos": [0, 0]}})",
         {"plant.payload.pos", "[x, y, z]"});
  expect(spec, R"({"servo_gain_scale": {"wings": 1}})",
         {"plant.servo_gain_scale.wings", "unknown key", "all, legs"});
  expect(spec, R"({"mass_scale": 0})", {"plant.mass_scale", "(0, inf)"});
  expect(spec, R"([1, 2])", {"plant", "expected an object"});
  expect(ranges, R"({"friction": 0.5})", {"plant_randomization.friction", "[lo, hi]"});
  expect(ranges, R"({"friction": [0.9, 0.5]})", {"plant_randomization.friction", "lo must be"});
  expect(ranges, R"({"payload": {"body": "torso_link", "mass": [0, 5], "pos": [[0, 1]]}})",
         {"plant_randomization.payload.pos"});
  expect(ranges, R"({"payload": {"mass": [0, 5]}})", {"plant_randomization.payload.body"});
  expect(ranges, R"({"servo_gain_scale": {"legs": [1, 1], "knees": [1, 1]}})",
         {"plant_randomization.servo_gain_scale", "disjoint"});
}

// A spec's error under another section's name: only a leading "plant." key is renamed.
TEST(InSection, RenamesTheLeadingPlantKeyOnly) {
  EXPECT_EQ(InSection("plant.friction: got -1; allowed: [1e-05, inf)", "planner_model"),
            "planner_model.friction: got -1; allowed: [1e-05, inf)");
  EXPECT_EQ(InSection("plant.payload.body: missing", "plant_randomization"),
            "plant_randomization.payload.body: missing");
  EXPECT_EQ(InSection("plant: the model has no body 'pelvis'", "planner_model"),
            "plant: the model has no body 'pelvis'");
  EXPECT_EQ(InSection("--plant: not valid JSON", "planner_model"), "--plant: not valid JSON");
}

}  // namespace
}  // namespace hbmpc::plant
