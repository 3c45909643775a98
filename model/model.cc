#include "model/model.h"

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <stdexcept>

namespace hbmpc::model {

std::string AssetsDir() {
  if (const char* env = std::getenv("HBMPC_ASSETS"); env != nullptr && *env != '\0') return env;
  return HBMPC_ASSETS_DIR;
}

std::string ResolveScene(const std::string& name_or_path) {
  const bool is_path = name_or_path.find('/') != std::string::npos ||
                       name_or_path.ends_with(".xml") || name_or_path.ends_with(".mjb");
  if (is_path) return name_or_path;
  return AssetsDir() + "/scenes/" + name_or_path + ".xml";
}

ModelPtr LoadModel(const std::string& path) {
  if (!std::filesystem::exists(path)) {
    throw std::runtime_error("scene file '" + path +
                             "' does not exist (give a scene name such as stand, walk, push, or a "
                             "path to an MJCF .xml file)");
  }
  char error[1024] = "";
  mjModel* m = nullptr;
  if (path.ends_with(".mjb")) {
    m = mj_loadModel(path.c_str(), nullptr);
    if (m == nullptr)
      std::snprintf(error, sizeof(error), "not a MuJoCo %s binary model", mj_versionString());
  } else {
    m = mj_loadXML(path.c_str(), nullptr, error, sizeof(error));
  }
  if (m == nullptr) {
    throw std::runtime_error("cannot compile scene '" + path + "': " + error);
  }
  return ModelPtr(m);
}

DataPtr MakeData(const mjModel* m) {
  mjData* d = mj_makeData(m);
  if (d == nullptr) throw std::runtime_error("mj_makeData failed (out of memory?)");
  return DataPtr(d);
}

int RequireId(const mjModel* m, mjtObj type, const std::string& name) {
  const int id = mj_name2id(m, type, name.c_str());
  if (id < 0) {
    throw std::runtime_error("the model has no " + std::string(mju_type2Str(type)) + " named '" +
                             name + "'");
  }
  return id;
}

}  // namespace hbmpc::model
