#pragma once
// Loads the project's scenes for the asset tests, failing the test with MuJoCo's message.

#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include <array>
#include <memory>
#include <string>

namespace hbmpc::assets {

struct ModelFree {
  void operator()(mjModel* m) const { mj_deleteModel(m); }
};
struct DataFree {
  void operator()(mjData* d) const { mj_deleteData(d); }
};
using Model = std::unique_ptr<mjModel, ModelFree>;
using Data = std::unique_ptr<mjData, DataFree>;

inline std::string ScenePath(const std::string& scene) {
  return std::string(HBMPC_ASSETS_DIR) + "/scenes/" + scene + ".xml";
}

// Null (with a test failure naming the file) when MuJoCo rejects the file.
inline Model LoadFile(const std::string& path) {
  std::array<char, 1024> error{};
  Model model(mj_loadXML(path.c_str(), nullptr, error.data(), error.size()));
  EXPECT_NE(model, nullptr) << path << ": " << error.data();
  return model;
}

// Names parameterised tests after their scene ("Assets/SceneAtHome.HeadHeight/push").
inline std::string SceneTestName(const testing::TestParamInfo<std::string>& scene) {
  return scene.param;
}

inline Model LoadScene(const std::string& scene) { return LoadFile(ScenePath(scene)); }

// Data reset to keyframe `home`, with positions, velocities and sensors computed.
inline Data AtHome(const mjModel* m) {
  Data data(mj_makeData(m));
  const int home = mj_name2id(m, mjOBJ_KEY, "home");
  EXPECT_GE(home, 0) << "no keyframe named home";
  if (home >= 0) mj_resetDataKeyframe(m, data.get(), home);
  mj_forward(m, data.get());
  return data;
}

}  // namespace hbmpc::assets
