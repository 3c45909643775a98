#pragma once
// The real scenes from assets/, posed by hand and run through mj_forward, so the reward tests read
// sensordata exactly as the sim publishes it.

#include <mujoco/mujoco.h>

#include <span>
#include <string>

#include "model/model.h"

namespace hbmpc::rewards::testing {

struct PosedScene {
  explicit PosedScene(const std::string& scene);

  // Keyframe `home` (qpos, ctrl = the home pose), zero velocity, mj_forward.
  void GoHome();
  // Every servo's ctrl set so that its force kp·(ctrl − q) − kv·q̇ equals `force` (N·m) at the
  // current state with joint velocities zero, then mj_forward.
  void SetServoForces(double force);
  void Forward() { mj_forward(m.get(), d.get()); }

  std::span<const double> sensordata() const { return {d->sensordata, size_t(m->nsensordata)}; }
  std::span<const double> ctrl() const { return {d->ctrl, size_t(m->nu)}; }
  std::span<const double> qpos() const { return {d->qpos, size_t(m->nq)}; }
  double* JointQpos(const std::string& joint);
  const double* Site(const std::string& site) const;

  model::ModelPtr m;
  model::DataPtr d;
};

}  // namespace hbmpc::rewards::testing
