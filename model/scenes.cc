#include "model/scenes.h"

#include <array>

#include "model/model.h"

namespace hbmpc::model {
namespace {

constexpr std::array<std::string_view, 3> kShippedScenes = {"stand", "walk", "push"};

}  // namespace

std::optional<std::string> ShippedScene(std::string_view name) {
  for (std::string_view scene : kShippedScenes) {
    if (name == scene) return AssetsDir() + "/scenes/" + std::string(scene) + ".xml";
  }
  return std::nullopt;
}

std::string ShippedSceneNames() {
  std::string names;
  for (std::string_view scene : kShippedScenes) {
    if (!names.empty()) names += ", ";
    names += scene;
  }
  return names;
}

}  // namespace hbmpc::model
