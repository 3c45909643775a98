// The scenes at keyframe `home`: heights, contacts, and the sensor contract other code reads.

#include <gtest/gtest.h>
#include <mujoco/mujoco.h>
#include <unistd.h>

#include <array>
#include <filesystem>
#include <string>
#include <string_view>

#include "tests/assets/scene_loader.h"

namespace hbmpc::assets {
namespace {

struct SensorSpec {
  std::string_view name;
  mjtSensor type;
  mjtObj objtype;
  std::string_view object;
  int dim;
};

// The contract, in order. Orientation and pelvis-position sensors read the body frame (xbody).
constexpr std::array<SensorSpec, 40> kRobotSensors{{
    {"head_pos", mjSENS_FRAMEPOS, mjOBJ_SITE, "head", 3},
    {"torso_zaxis", mjSENS_FRAMEZAXIS, mjOBJ_XBODY, "torso_link", 3},
    {"pelvis_subtreelinvel", mjSENS_SUBTREELINVEL, mjOBJ_BODY, "pelvis", 3},
    {"left_hip_yaw_force", mjSENS_ACTUATORFRC, mjOBJ_ACTUATOR, "left_hip_yaw", 1},
    {"left_hip_roll_force", mjSENS_ACTUATORFRC, mjOBJ_ACTUATOR, "left_hip_roll", 1},
    {"left_hip_pitch_force", mjSENS_ACTUATORFRC, mjOBJ_ACTUATOR, "left_hip_pitch", 1},
    {"left_knee_force", mjSENS_ACTUATORFRC, mjOBJ_ACTUATOR, "left_knee", 1},
    {"left_ankle_force", mjSENS_ACTUATORFRC, mjOBJ_ACTUATOR, "left_ankle", 1},
    {"right_hip_yaw_force", mjSENS_ACTUATORFRC, mjOBJ_ACTUATOR, "right_hip_yaw", 1},
    {"right_hip_roll_force", mjSENS_ACTUATORFRC, mjOBJ_ACTUATOR, "right_hip_roll", 1},
    {"right_hip_pitch_force", mjSENS_ACTUATORFRC, mjOBJ_ACTUATOR, "right_hip_pitch", 1},
    {"right_knee_force", mjSENS_ACTUATORFRC, mjOBJ_ACTUATOR, "right_knee", 1},
    {"right_ankle_force", mjSENS_ACTUATORFRC, mjOBJ_ACTUATOR, "right_ankle", 1},
    {"torso_force", mjSENS_ACTUATORFRC, mjOBJ_ACTUATOR, "torso", 1},
    {"left_shoulder_pitch_force", mjSENS_ACTUATORFRC, mjOBJ_ACTUATOR, "left_shoulder_pitch", 1},
    {"left_shoulder_roll_force", mjSENS_ACTUATORFRC, mjOBJ_ACTUATOR, "left_shoulder_roll", 1},
    {"left_shoulder_yaw_force", mjSENS_ACTUATORFRC, mjOBJ_ACTUATOR, "left_shoulder_yaw", 1},
    {"left_elbow_force", mjSENS_ACTUATORFRC, mjOBJ_ACTUATOR, "left_elbow", 1},
    {"right_shoulder_pitch_force", mjSENS_ACTUATORFRC, mjOBJ_ACTUATOR, "right_shoulder_pitch", 1},
    {"right_shoulder_roll_force", mjSENS_ACTUATORFRC, mjOBJ_ACTUATOR, "right_shoulder_roll", 1},
    {"right_shoulder_yaw_force", mjSENS_ACTUATORFRC, mjOBJ_ACTUATOR, "right_shoulder_yaw", 1},
    {"right_elbow_force", mjSENS_ACTUATORFRC, mjOBJ_ACTUATOR, "right_elbow", 1},
    {"left_hand_pos", mjSENS_FRAMEPOS, mjOBJ_SITE, "left_hand", 3},
    {"right_hand_pos", mjSENS_FRAMEPOS, mjOBJ_SITE, "right_hand", 3},
    {"left_foot_pos", mjSENS_FRAMEPOS, mjOBJ_SITE, "left_foot", 3},
    {"right_foot_pos", mjSENS_FRAMEPOS, mjOBJ_SITE, "right_foot", 3},
    {"pelvis_pos", mjSENS_FRAMEPOS, mjOBJ_XBODY, "pelvis", 3},
    {"torso_subtreecom", mjSENS_SUBTREECOM, mjOBJ_BODY, "torso_link", 3},
    {"torso_subtreelinvel", mjSENS_SUBTREELINVEL, mjOBJ_BODY, "torso_link", 3},
    {"pelvis_zaxis", mjSENS_FRAMEZAXIS, mjOBJ_XBODY, "pelvis", 3},
    {"left_foot_zaxis", mjSENS_FRAMEZAXIS, mjOBJ_SITE, "left_foot", 3},
    {"right_foot_zaxis", mjSENS_FRAMEZAXIS, mjOBJ_SITE, "right_foot", 3},
    {"torso_xaxis", mjSENS_FRAMEXAXIS, mjOBJ_XBODY, "torso_link", 3},
    {"pelvis_xaxis", mjSENS_FRAMEXAXIS, mjOBJ_XBODY, "pelvis", 3},
    {"left_foot_xaxis", mjSENS_FRAMEXAXIS, mjOBJ_SITE, "left_foot", 3},
    {"right_foot_xaxis", mjSENS_FRAMEXAXIS, mjOBJ_SITE, "right_foot", 3},
    {"left_foot_linvel", mjSENS_FRAMELINVEL, mjOBJ_SITE, "left_foot", 3},
    {"right_foot_linvel", mjSENS_FRAMELINVEL, mjOBJ_SITE, "right_foot", 3},
    {"left_foot_force", mjSENS_FORCE, mjOBJ_SITE, "left_foot", 3},
    {"right_foot_force", mjSENS_FORCE, mjOBJ_SITE, "right_foot", 3},
}};

// The sensor's object, as the id space its objtype names (xbody and body share body ids).
int SensorObjectId(const mjModel* m, const SensorSpec& spec) {
  const mjtObj lookup = spec.objtype == mjOBJ_XBODY ? mjOBJ_BODY : spec.objtype;
  return mj_name2id(m, lookup, std::string(spec.object).c_str());
}

const mjtNum* Reading(const mjModel* m, const mjData* d, const char* name) {
  const int id = mj_name2id(m, mjOBJ_SENSOR, name);
  EXPECT_GE(id, 0) << "no sensor " << name;
  return id < 0 ? nullptr : d->sensordata + m->sensor_adr[id];
}

class SceneAtHome : public testing::TestWithParam<std::string> {
 protected:
  void SetUp() override {
    model_ = LoadScene(GetParam());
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

TEST_P(SceneAtHome, HeadAndPelvisHeightsAreHumanoidBenchs) {
  const mjData* d = data_.get();
  EXPECT_NEAR(d->site_xpos[3 * Id(mjOBJ_SITE, "head") + 2], 1.680, 0.005);
  EXPECT_NEAR(d->xpos[3 * Id(mjOBJ_BODY, "pelvis") + 2], 0.98, 1e-12);
  // h1.md 1.5: feet sites at (0.0395, +-0.2029, 0.019), hands at (0.3285, +-0.2135, 1.0766).
  const mjtNum* left_foot = d->site_xpos + 3 * Id(mjOBJ_SITE, "left_foot");
  EXPECT_NEAR(left_foot[0], 0.0395, 5e-4);
  EXPECT_NEAR(left_foot[1], 0.2029, 5e-4);
  EXPECT_NEAR(left_foot[2], 0.019, 5e-4);
  const mjtNum* right_hand = d->site_xpos + 3 * Id(mjOBJ_SITE, "right_hand");
  EXPECT_NEAR(right_hand[0], 0.3285, 5e-4);
  EXPECT_NEAR(right_hand[1], -0.2135, 5e-4);
  EXPECT_NEAR(right_hand[2], 1.0766, 5e-4);
}

TEST_P(SceneAtHome, OnlyFootSolesTouchTheFloorFourCornersEach) {
  const mjModel* m = model_.get();
  const mjData* d = data_.get();
  const int floor = Id(mjOBJ_GEOM, "floor");
  const int left = Id(mjOBJ_GEOM, "left_foot_sole");
  const int right = Id(mjOBJ_GEOM, "right_foot_sole");
  const int box = mj_name2id(m, mjOBJ_GEOM, "box_geom");
  const int table_top = mj_name2id(m, mjOBJ_GEOM, "table_top");
  int left_contacts = 0, right_contacts = 0, box_on_table = 0;
  for (int i = 0; i < d->ncon; ++i) {
    const int g1 = d->contact[i].geom1;
    const int g2 = d->contact[i].geom2;
    auto is_pair = [&](int a, int b) { return (g1 == a && g2 == b) || (g1 == b && g2 == a); };
    if (is_pair(floor, left)) {
      ++left_contacts;
    } else if (is_pair(floor, right)) {
      ++right_contacts;
    } else if (box >= 0 && is_pair(table_top, box)) {
      ++box_on_table;  // push only: the box starts resting on the table
    } else {
      ADD_FAILURE() << "unexpected contact " << mj_id2name(m, mjOBJ_GEOM, g1) << " - "
                    << mj_id2name(m, mjOBJ_GEOM, g2);
    }
    // The keyframe puts the soles 1 mm into the floor and the box exactly on the table.
    EXPECT_LT(std::abs(d->contact[i].dist), 2e-3);
  }
  EXPECT_EQ(left_contacts, 4);
  EXPECT_EQ(right_contacts, 4);
  EXPECT_EQ(box_on_table, GetParam() == "push" ? 4 : 0);
}

TEST_P(SceneAtHome, SensorsAreTheContractInOrder) {
  const mjModel* m = model_.get();
  const int expected_count = GetParam() == "push" ? 41 : 40;
  ASSERT_EQ(m->nsensor, expected_count);
  int adr = 0;
  for (std::size_t i = 0; i < kRobotSensors.size(); ++i) {
    const SensorSpec& spec = kRobotSensors[i];
    SCOPED_TRACE(std::string(spec.name));
    const int id = mj_name2id(m, mjOBJ_SENSOR, std::string(spec.name).c_str());
    ASSERT_EQ(id, static_cast<int>(i));
    EXPECT_EQ(m->sensor_type[id], spec.type);
    EXPECT_EQ(m->sensor_objtype[id], spec.objtype);
    EXPECT_EQ(m->sensor_objid[id], SensorObjectId(m, spec));
    EXPECT_EQ(m->sensor_dim[id], spec.dim);
    EXPECT_EQ(m->sensor_adr[id], adr);
    adr += spec.dim;
  }
  EXPECT_EQ(adr, 82);
  EXPECT_EQ(m->nsensordata, GetParam() == "push" ? 85 : 82);
}

TEST_P(SceneAtHome, FrameSensorsReadTheBodyFrameNotTheInertialFrame) {
  // Tilt and yaw the robot so that a wrong frame shows: the torso's inertial frame is turned a
  // fraction of a degree from its body frame, the pelvis's by about 90 degrees.
  const mjModel* m = model_.get();
  mjData* d = data_.get();
  const mjtNum axis[3] = {1, 2, 0.5};
  mju_axisAngle2Quat(d->qpos + 3, axis, 0.7);
  d->qpos[7 + 10] = 0.9;  // torso joint
  mj_forward(m, d);
  const int torso = Id(mjOBJ_BODY, "torso_link");
  const int pelvis = Id(mjOBJ_BODY, "pelvis");
  const mjtNum* torso_z = Reading(m, d, "torso_zaxis");
  const mjtNum* torso_x = Reading(m, d, "torso_xaxis");
  const mjtNum* pelvis_z = Reading(m, d, "pelvis_zaxis");
  const mjtNum* pelvis_x = Reading(m, d, "pelvis_xaxis");
  const mjtNum* pelvis_pos = Reading(m, d, "pelvis_pos");
  ASSERT_TRUE(torso_z && torso_x && pelvis_z && pelvis_x && pelvis_pos);
  for (int r = 0; r < 3; ++r) {
    // Column c of the row-major xmat is the body's c axis in world coordinates.
    EXPECT_NEAR(torso_x[r], d->xmat[9 * torso + 3 * r + 0], 1e-12);
    EXPECT_NEAR(torso_z[r], d->xmat[9 * torso + 3 * r + 2], 1e-12);
    EXPECT_NEAR(pelvis_x[r], d->xmat[9 * pelvis + 3 * r + 0], 1e-12);
    EXPECT_NEAR(pelvis_z[r], d->xmat[9 * pelvis + 3 * r + 2], 1e-12);
    EXPECT_NEAR(pelvis_pos[r], d->xpos[3 * pelvis + r], 1e-12);
  }
  // torso_upright in the reward is R[2,2] of the body frame.
  EXPECT_NEAR(torso_z[2], d->xmat[9 * torso + 8], 1e-12);
  EXPECT_GT(std::abs(pelvis_z[2] - d->ximat[9 * pelvis + 8]), 0.1);
}

TEST_P(SceneAtHome, SiteSensorsFollowTheirSites) {
  const mjModel* m = model_.get();
  const mjData* d = data_.get();
  for (const char* site : {"head", "left_hand", "right_hand", "left_foot", "right_foot"}) {
    const std::string sensor = std::string(site) + "_pos";
    const mjtNum* reading = Reading(m, d, sensor.c_str());
    ASSERT_NE(reading, nullptr);
    for (int k = 0; k < 3; ++k) {
      EXPECT_NEAR(reading[k], d->site_xpos[3 * Id(mjOBJ_SITE, site) + k], 1e-12) << site;
    }
  }
  // Feet flat at home: the sole's z axis is world up, its x axis world forward.
  const mjtNum* left_z = Reading(m, d, "left_foot_zaxis");
  const mjtNum* right_x = Reading(m, d, "right_foot_xaxis");
  ASSERT_TRUE(left_z && right_x);
  EXPECT_NEAR(left_z[2], 1.0, 1e-9);
  EXPECT_NEAR(right_x[0], 1.0, 1e-9);
}

TEST_P(SceneAtHome, VelocitySensorsMeasureAKnownTranslation) {
  // A pure base translation at 0.5 m/s along x moves every robot body, and the feet, at 0.5 m/s.
  const mjModel* m = model_.get();
  mjData* d = data_.get();
  mju_zero(d->qvel, m->nv);
  d->qvel[0] = 0.5;
  mj_forward(m, d);
  for (const char* name :
       {"pelvis_subtreelinvel", "torso_subtreelinvel", "left_foot_linvel", "right_foot_linvel"}) {
    const mjtNum* v = Reading(m, d, name);
    ASSERT_NE(v, nullptr);
    EXPECT_NEAR(v[0], 0.5, 1e-9) << name;
    EXPECT_NEAR(v[1], 0.0, 1e-9) << name;
    EXPECT_NEAR(v[2], 0.0, 1e-9) << name;
  }
}

TEST_P(SceneAtHome, SubtreeComIsTheMassWeightedTorsoSubtree) {
  const mjModel* m = model_.get();
  const mjData* d = data_.get();
  const int torso = Id(mjOBJ_BODY, "torso_link");
  mjtNum weighted[3] = {0, 0, 0};
  mjtNum mass = 0;
  for (int b = torso; b < m->nbody; ++b) {
    bool in_subtree = false;
    for (int a = b; a > 0; a = m->body_parentid[a]) in_subtree |= a == torso;
    if (!in_subtree) continue;
    mju_addToScl3(weighted, d->xipos + 3 * b, m->body_mass[b]);
    mass += m->body_mass[b];
  }
  const mjtNum* com = Reading(m, d, "torso_subtreecom");
  ASSERT_NE(com, nullptr);
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(com[k], weighted[k] / mass, 1e-12);
}

TEST_P(SceneAtHome, IncludeResolvesFromAnyWorkingDirectory) {
  const std::filesystem::path previous = std::filesystem::current_path();
  for (const char* cwd : {"/", HBMPC_ASSETS_DIR "/h1"}) {
    std::filesystem::current_path(cwd);
    EXPECT_NE(LoadScene(GetParam()), nullptr) << "from " << cwd;
  }
  // A relative scene path is resolved against the working directory, and its include against
  // the scene's own folder.
  std::filesystem::current_path(HBMPC_ASSETS_DIR);
  EXPECT_NE(LoadFile("scenes/" + GetParam() + ".xml"), nullptr);
  std::filesystem::current_path(previous);
}

INSTANTIATE_TEST_SUITE_P(Assets, SceneAtHome, testing::Values("stand", "walk", "push"),
                         SceneTestName);

TEST(AssetsWalkScene, TrackingCameraFollowsTheRobot) {
  Model model = LoadScene("walk");
  ASSERT_NE(model, nullptr);
  Data data = AtHome(model.get());
  const int camera = mj_name2id(model.get(), mjOBJ_CAMERA, "track");
  ASSERT_GE(camera, 0);
  const mjtNum before[3] = {data->cam_xpos[3 * camera], data->cam_xpos[3 * camera + 1],
                            data->cam_xpos[3 * camera + 2]};
  data->qpos[0] += 3.0;
  mj_forward(model.get(), data.get());
  EXPECT_NEAR(data->cam_xpos[3 * camera] - before[0], 3.0, 1e-9);
  EXPECT_NEAR(data->cam_xpos[3 * camera + 1] - before[1], 0.0, 1e-9);
  EXPECT_NEAR(data->cam_xpos[3 * camera + 2] - before[2], 0.0, 1e-9);
}

}  // namespace
}  // namespace hbmpc::assets
