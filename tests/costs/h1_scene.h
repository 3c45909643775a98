#pragma once
// A task scene at a chosen state, with the ResidualInputs a physics step would hand the cost.

#include <mujoco/mujoco.h>

#include <string>
#include <vector>

#include "costs/cost.h"
#include "model/model.h"

namespace hbmpc::costs::testing {

struct H1Scene {
  // Loads the project scene ("stand", "walk", "push") and puts it at `home` (qpos, ctrl, mocap),
  // zero velocity, after mj_forward.
  explicit H1Scene(const std::string& scene);

  // mj_forward at the current qpos/qvel/ctrl, so that sensordata matches the state.
  void Forward() { mj_forward(m.get(), d.get()); }

  // Points at d's arrays. Tests that edit sensor values by hand use SyntheticInputs instead.
  ResidualInputs Inputs() const;

  // A copy of sensordata that tests may edit, with the ResidualInputs pointing at it.
  ResidualInputs SyntheticInputs();

  double* SensorInCopy(const char* name);  // into the copy SyntheticInputs uses

  model::ModelPtr m;
  model::DataPtr d;
  std::vector<double> sensordata_copy;
};

// Residual of `cost` at `in` as a vector.
std::vector<double> ResidualAt(const Cost& cost, const mjModel* m, const ResidualInputs& in);

// Offset of a term's first entry in the residual; throws std::out_of_range for an unknown name.
int TermOffset(const Cost& cost, const std::string& name);

}  // namespace hbmpc::costs::testing
