#include "costs/h1_sensors.h"

#include <stdexcept>
#include <string>

namespace hbmpc::costs {
namespace {

int Resolve(const mjModel* m, const char* name, mjtSensor type, std::string* problems) {
  const int id = mj_name2id(m, mjOBJ_SENSOR, name);
  if (id < 0) {
    *problems += std::string("\n  missing sensor '") + name + "'";
    return kAbsent;
  }
  if (m->sensor_type[id] != type || m->sensor_dim[id] != 3) {
    *problems += std::string("\n  sensor '") + name + "' has type " +
                 std::to_string(m->sensor_type[id]) + " and dim " +
                 std::to_string(m->sensor_dim[id]) + ", expected type " + std::to_string(type) +
                 " and dim 3";
    return kAbsent;
  }
  return m->sensor_adr[id];
}

}  // namespace

H1SensorAddresses ResolveH1Sensors(const mjModel* m, bool need_box) {
  std::string problems;
  H1SensorAddresses a;
  a.head_pos = Resolve(m, "head_pos", mjSENS_FRAMEPOS, &problems);
  a.torso_zaxis = Resolve(m, "torso_zaxis", mjSENS_FRAMEZAXIS, &problems);
  a.pelvis_subtreelinvel = Resolve(m, "pelvis_subtreelinvel", mjSENS_SUBTREELINVEL, &problems);
  a.left_hand_pos = Resolve(m, "left_hand_pos", mjSENS_FRAMEPOS, &problems);
  a.right_hand_pos = Resolve(m, "right_hand_pos", mjSENS_FRAMEPOS, &problems);
  a.left_foot_pos = Resolve(m, "left_foot_pos", mjSENS_FRAMEPOS, &problems);
  a.right_foot_pos = Resolve(m, "right_foot_pos", mjSENS_FRAMEPOS, &problems);
  a.pelvis_pos = Resolve(m, "pelvis_pos", mjSENS_FRAMEPOS, &problems);
  a.torso_subtreecom = Resolve(m, "torso_subtreecom", mjSENS_SUBTREECOM, &problems);
  a.torso_subtreelinvel = Resolve(m, "torso_subtreelinvel", mjSENS_SUBTREELINVEL, &problems);
  a.pelvis_zaxis = Resolve(m, "pelvis_zaxis", mjSENS_FRAMEZAXIS, &problems);
  a.left_foot_zaxis = Resolve(m, "left_foot_zaxis", mjSENS_FRAMEZAXIS, &problems);
  a.right_foot_zaxis = Resolve(m, "right_foot_zaxis", mjSENS_FRAMEZAXIS, &problems);
  a.torso_xaxis = Resolve(m, "torso_xaxis", mjSENS_FRAMEXAXIS, &problems);
  a.pelvis_xaxis = Resolve(m, "pelvis_xaxis", mjSENS_FRAMEXAXIS, &problems);
  a.left_foot_xaxis = Resolve(m, "left_foot_xaxis", mjSENS_FRAMEXAXIS, &problems);
  a.right_foot_xaxis = Resolve(m, "right_foot_xaxis", mjSENS_FRAMEXAXIS, &problems);
  a.left_foot_linvel = Resolve(m, "left_foot_linvel", mjSENS_FRAMELINVEL, &problems);
  a.right_foot_linvel = Resolve(m, "right_foot_linvel", mjSENS_FRAMELINVEL, &problems);
  a.left_foot_force = Resolve(m, "left_foot_force", mjSENS_FORCE, &problems);
  a.right_foot_force = Resolve(m, "right_foot_force", mjSENS_FORCE, &problems);
  if (need_box) a.box_pos = Resolve(m, "box_pos", mjSENS_FRAMEPOS, &problems);
  if (!problems.empty()) {
    throw std::runtime_error(
        "H1 task cost: the model lacks sensors it reads (see assets/README.md):" + problems);
  }
  return a;
}

H1Readings ReadH1Sensors(const H1SensorAddresses& a, const double* s) {
  return H1Readings{
      .head_pos = s + a.head_pos,
      .torso_zaxis = s + a.torso_zaxis,
      .pelvis_subtreelinvel = s + a.pelvis_subtreelinvel,
      .left_hand_pos = s + a.left_hand_pos,
      .right_hand_pos = s + a.right_hand_pos,
      .left_foot_pos = s + a.left_foot_pos,
      .right_foot_pos = s + a.right_foot_pos,
      .pelvis_pos = s + a.pelvis_pos,
      .torso_subtreecom = s + a.torso_subtreecom,
      .torso_subtreelinvel = s + a.torso_subtreelinvel,
      .pelvis_zaxis = s + a.pelvis_zaxis,
      .left_foot_zaxis = s + a.left_foot_zaxis,
      .right_foot_zaxis = s + a.right_foot_zaxis,
      .torso_xaxis = s + a.torso_xaxis,
      .pelvis_xaxis = s + a.pelvis_xaxis,
      .left_foot_xaxis = s + a.left_foot_xaxis,
      .right_foot_xaxis = s + a.right_foot_xaxis,
      .left_foot_linvel = s + a.left_foot_linvel,
      .right_foot_linvel = s + a.right_foot_linvel,
      .left_foot_force = s + a.left_foot_force,
      .right_foot_force = s + a.right_foot_force,
      .box_pos = a.box_pos == kAbsent ? nullptr : s + a.box_pos,
  };
}

}  // namespace hbmpc::costs
