#include "state_estimator/robot_layout.h"

#include <stdexcept>

namespace hbmpc::state_estimator {
namespace {

int Require(const mjModel* m, mjtObj type, const std::string& name, const char* what) {
  const int id = mj_name2id(m, type, name.c_str());
  if (id < 0) {
    throw std::runtime_error(std::string("state estimator: the model has no ") + what + " '" +
                             name + "' (RobotNames names the robot's parts)");
  }
  return id;
}

}  // namespace

RobotLayout MakeRobotLayout(const mjModel* m, const RobotNames& names) {
  RobotLayout l;
  l.base_body = Require(m, mjOBJ_BODY, names.base_body, "body");
  l.imu_site = Require(m, mjOBJ_SITE, names.imu_site, "site");
  for (int i = 0; i < 2; ++i) {
    l.foot_sites[i] = Require(m, mjOBJ_SITE, names.foot_sites[i], "site");
    l.sole_geoms[i] = Require(m, mjOBJ_GEOM, names.sole_geoms[i], "geom");
    if (m->geom_type[l.sole_geoms[i]] != mjGEOM_BOX) {
      throw std::runtime_error("state estimator: sole geom '" + names.sole_geoms[i] +
                               "' must be a box (its corners are the floor contact points)");
    }
  }
  const int base_joint = m->body_jntadr[l.base_body];
  if (base_joint < 0 || m->jnt_type[base_joint] != mjJNT_FREE) {
    throw std::runtime_error("state estimator: base body '" + names.base_body +
                             "' must carry a free joint");
  }
  l.base_qpos = m->jnt_qposadr[base_joint];
  l.base_dof = m->jnt_dofadr[base_joint];
  const int root = m->body_rootid[l.base_body];
  std::vector<bool> measured(m->njnt, false);
  measured[base_joint] = true;
  for (int a = 0; a < m->nu; ++a) {
    const int j = m->actuator_trnid[2 * a];
    if (m->actuator_trntype[a] != mjTRN_JOINT || j < 0 ||
        (m->jnt_type[j] != mjJNT_HINGE && m->jnt_type[j] != mjJNT_SLIDE) ||
        m->body_rootid[m->jnt_bodyid[j]] != root) {
      throw std::runtime_error(std::string("state estimator: actuator '") +
                               mj_id2name(m, mjOBJ_ACTUATOR, a) +
                               "' must drive a hinge or slide joint of the robot (its encoder)");
    }
    measured[j] = true;
    l.joint_qpos.push_back(m->jnt_qposadr[j]);
    l.joint_dof.push_back(m->jnt_dofadr[j]);
  }
  for (int j = 0; j < m->njnt; ++j) {
    const bool robot = m->body_rootid[m->jnt_bodyid[j]] == root;
    if (robot && !measured[j]) {
      throw std::runtime_error(std::string("state estimator: robot joint '") +
                               mj_id2name(m, mjOBJ_JOINT, j) +
                               "' has no actuator, so no encoder measures it");
    }
    if (robot) continue;
    const int nq = m->jnt_type[j] == mjJNT_FREE ? 7 : m->jnt_type[j] == mjJNT_BALL ? 4 : 1;
    const int nv = m->jnt_type[j] == mjJNT_FREE ? 6 : m->jnt_type[j] == mjJNT_BALL ? 3 : 1;
    l.object_qpos.push_back({m->jnt_qposadr[j], nq});
    l.object_dof.push_back({m->jnt_dofadr[j], nv});
    l.num_object_qpos += nq;
    l.num_object_dof += nv;
  }
  return l;
}

}  // namespace hbmpc::state_estimator
