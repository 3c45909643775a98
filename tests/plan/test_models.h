#pragma once
// Small MJCF models for the plan tests, compiled from strings through a MuJoCo VFS.

#include <mujoco/mujoco.h>

#include <memory>
#include <string>

namespace hbmpc::plan::testing {

struct ModelDeleter {
  void operator()(mjModel* m) const { mj_deleteModel(m); }
};
using ModelPtr = std::unique_ptr<mjModel, ModelDeleter>;

// Throws std::runtime_error with MuJoCo's message if the XML does not compile.
ModelPtr LoadXmlString(const std::string& xml);

// Two hinges (shoulder, elbow), three actuators: shoulder servo (not ctrl-limited), elbow servo
// (ctrlrange [-2, 2]) and an integrator on the shoulder (na = 1). nq = nv = 2, nu = 3, ndx = 5.
ModelPtr ArmModel();

// A free-floating box with one hinge and a motor: nq = 8, nv = 7, na = 0, nu = 1, ndx = 14.
ModelPtr FloatingModel();

}  // namespace hbmpc::plan::testing
