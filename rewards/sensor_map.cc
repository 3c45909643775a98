#include "rewards/sensor_map.h"

#include <stdexcept>
#include <string>

namespace hbmpc::rewards {
namespace {

struct Expected {
  const char* name;
  mjtSensor type;
  int dim;
};

// Appends to `problems` and returns kNotInModel when the sensor is absent (and required) or not
// what the reward expects; otherwise returns its address.
int Resolve(const mjModel* m, const std::string& name, mjtSensor type, int dim, int objid,
            bool required, std::string* problems) {
  const int id = mj_name2id(m, mjOBJ_SENSOR, name.c_str());
  if (id < 0) {
    if (required) *problems += "\n  missing sensor '" + name + "'";
    return kNotInModel;
  }
  if (m->sensor_type[id] != type || m->sensor_dim[id] != dim) {
    *problems += "\n  sensor '" + name + "' has type " + std::to_string(m->sensor_type[id]) +
                 " and dim " + std::to_string(m->sensor_dim[id]) + ", expected type " +
                 std::to_string(type) + " and dim " + std::to_string(dim);
    return kNotInModel;
  }
  if (objid >= 0 && m->sensor_objid[id] != objid) {
    *problems += "\n  sensor '" + name + "' measures actuator " +
                 std::to_string(m->sensor_objid[id]) + ", expected actuator " +
                 std::to_string(objid);
    return kNotInModel;
  }
  return m->sensor_adr[id];
}

// The qpos address of body `box`'s free joint; kNotInModel (and, when required, a problem) when
// there is no such body or it is not a free body.
int ResolveBoxQpos(const mjModel* m, bool required, std::string* problems) {
  const int body = mj_name2id(m, mjOBJ_BODY, "box");
  if (body < 0) {
    if (required) *problems += "\n  missing body 'box'";
    return kNotInModel;
  }
  if (m->body_jntnum[body] != 1 || m->jnt_type[m->body_jntadr[body]] != mjJNT_FREE) {
    if (required) *problems += "\n  body 'box' must have exactly one joint, a free joint";
    return kNotInModel;
  }
  return m->jnt_qposadr[m->body_jntadr[body]];
}

}  // namespace

SensorMap ResolveSensors(const mjModel* m, TaskKind kind) {
  const bool posture_task = kind != TaskKind::kPush;
  const bool push_task = kind == TaskKind::kPush;
  std::string problems;
  SensorMap map;
  map.nsensordata = m->nsensordata;
  map.nq = m->nq;
  map.nu = m->nu;
  map.head_pos = Resolve(m, "head_pos", mjSENS_FRAMEPOS, 3, -1, posture_task, &problems);
  map.torso_zaxis = Resolve(m, "torso_zaxis", mjSENS_FRAMEZAXIS, 3, -1, posture_task, &problems);
  map.pelvis_subtreelinvel =
      Resolve(m, "pelvis_subtreelinvel", mjSENS_SUBTREELINVEL, 3, -1, posture_task, &problems);
  map.left_hand_pos = Resolve(m, "left_hand_pos", mjSENS_FRAMEPOS, 3, -1, push_task, &problems);
  map.box_pos = Resolve(m, "box_pos", mjSENS_FRAMEPOS, 3, -1, push_task, &problems);
  map.box_qpos = ResolveBoxQpos(m, push_task, &problems);
  map.actuator_force.reserve(m->nu);
  for (int i = 0; i < m->nu; ++i) {
    const char* actuator = mj_id2name(m, mjOBJ_ACTUATOR, i);
    const std::string name =
        (actuator ? std::string(actuator) : "actuator" + std::to_string(i)) + "_force";
    map.actuator_force.push_back(
        Resolve(m, name, mjSENS_ACTUATORFRC, 1, i, posture_task, &problems));
  }
  if (posture_task && m->nu == 0) problems += "\n  the model has no actuators";
  if (!problems.empty()) {
    throw std::runtime_error(
        "humanoidbench " + std::string(TaskKindName(kind)) +
        " reward: the model lacks the sensors it reads (see assets/README.md):" + problems);
  }
  return map;
}

}  // namespace hbmpc::rewards
