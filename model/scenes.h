#pragma once
// The scenes the project ships, looked up by name in a fixed table. Names that arrive in messages
// (an episode status's task) are looked up here and nowhere else: the path is made from the
// table's own entry, never from the name, so no message can make a process open a file of its
// choosing. model::ResolveScene (model.h), which also takes file paths, is for command lines and
// scenario files only.

#include <optional>
#include <string>
#include <string_view>

namespace hbmpc::model {

// "stand", "walk", "push" -> <assets>/scenes/<name>.xml (AssetsDir()); std::nullopt for any other
// string, compared byte for byte (no case folding, no trimming, no path).
std::optional<std::string> ShippedScene(std::string_view name);

// "stand, walk, push": the names ShippedScene knows, for messages that list them.
std::string ShippedSceneNames();

}  // namespace hbmpc::model
