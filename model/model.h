#pragma once
// Owning handles for MuJoCo models and data, and scene loading with errors that say what to fix.

#include <mujoco/mujoco.h>

#include <memory>
#include <string>

namespace hbmpc::model {

struct ModelDeleter {
  void operator()(mjModel* m) const { mj_deleteModel(m); }
};
struct DataDeleter {
  void operator()(mjData* d) const { mj_deleteData(d); }
};
using ModelPtr = std::unique_ptr<mjModel, ModelDeleter>;
using DataPtr = std::unique_ptr<mjData, DataDeleter>;

// The folder holding the project's scenes: $HBMPC_ASSETS if set, else the source tree's assets/.
std::string AssetsDir();

// Command lines only (a path is fine there; a name from a message: ShippedScene, scenes.h).
std::string ResolveScene(const std::string& name_or_path);

// Compiles an MJCF (or .mjb) file. Throws std::runtime_error naming the file and MuJoCo's message.
ModelPtr LoadModel(const std::string& path);

DataPtr MakeData(const mjModel* m);

// Id of a named object or throws std::runtime_error naming the object and its type.
int RequireId(const mjModel* m, mjtObj type, const std::string& name);

}  // namespace hbmpc::model
