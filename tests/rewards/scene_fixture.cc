#include "tests/rewards/scene_fixture.h"

#include <stdexcept>

namespace hbmpc::rewards::testing {

PosedScene::PosedScene(const std::string& scene)
    : m(model::LoadModel(model::ResolveScene(scene))), d(model::MakeData(m.get())) {
  GoHome();
}

void PosedScene::GoHome() {
  mj_resetDataKeyframe(m.get(), d.get(), model::RequireId(m.get(), mjOBJ_KEY, "home"));
  mju_zero(d->qvel, m->nv);
  Forward();
}

void PosedScene::SetServoForces(double force) {
  for (int i = 0; i < m->nu; ++i) {
    const int joint = m->actuator_trnid[2 * i];
    const double kp = m->actuator_gainprm[i * mjNGAIN];
    d->qvel[m->jnt_dofadr[joint]] = 0;
    d->ctrl[i] = d->qpos[m->jnt_qposadr[joint]] + force / kp;
  }
  Forward();
}

double* PosedScene::JointQpos(const std::string& joint) {
  return d->qpos + m->jnt_qposadr[model::RequireId(m.get(), mjOBJ_JOINT, joint)];
}

const double* PosedScene::Site(const std::string& site) const {
  return d->site_xpos + 3 * model::RequireId(m.get(), mjOBJ_SITE, site);
}

}  // namespace hbmpc::rewards::testing
