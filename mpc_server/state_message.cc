#include "mpc_server/state_message.h"

namespace hbmpc::mpc_server {

void FromStateMessage(const hbmpc_msgs::robot_state_t& msg, PlannerState* out) {
  out->time = msg.time;
  out->qpos = msg.qpos;
  out->qvel = msg.qvel;
  out->act = msg.act;
  out->ctrl = msg.ctrl;
  out->mocap_pos.clear();
  out->mocap_quat.clear();
  for (int i = 0; i < msg.nmocap; ++i) {
    out->mocap_pos.insert(out->mocap_pos.end(), msg.mocap_pos[i].begin(), msg.mocap_pos[i].end());
    out->mocap_quat.insert(out->mocap_quat.end(), msg.mocap_quat[i].begin(),
                           msg.mocap_quat[i].end());
  }
}

}  // namespace hbmpc::mpc_server
