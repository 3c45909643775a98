// The lookup for scene names that arrive in messages: only the shipped scenes' exact names resolve,
// and only to the shipped files; a path, a near miss or an unknown name resolves to nothing.

#include "model/scenes.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <vector>

#include "model/model.h"

namespace hbmpc::model {
namespace {

TEST(ShippedScene, TheThreeShippedNamesGiveTheirAssetFiles) {
  for (const char* name : {"stand", "walk", "push"}) {
    const std::optional<std::string> path = ShippedScene(name);
    ASSERT_TRUE(path.has_value()) << name;
    EXPECT_EQ(*path, AssetsDir() + "/scenes/" + name + ".xml");
    EXPECT_TRUE(std::filesystem::exists(*path)) << *path;
    EXPECT_EQ(*path, ResolveScene(name));  // the command line's name means the same file
  }
  EXPECT_EQ(ShippedSceneNames(), "stand, walk, push");
}

// What a hostile episode status might carry: paths (absolute, relative, climbing out), file names,
// names the command line would take as paths, near misses of a shipped name, nothing at all.
TEST(ShippedScene, AnythingElseIsUnknown) {
  for (const std::string& name : std::vector<std::string>{
           "../../etc/passwd", "/tmp/x.xml", "nope", "", "stand.xml", "push.mjb", "scenes/stand",
           "./stand", "STAND", "Stand", " stand", "stand ", "stand\n", std::string("stand\0x", 7),
           "standwalk", "stan", "/etc/passwd", "walk/../push"}) {
    EXPECT_FALSE(ShippedScene(name).has_value()) << "'" << name << "'";
  }
}

// The command line keeps its file paths: that branch is ResolveScene's alone.
TEST(ResolveScene, TakesPathsFromTheCommandLine) {
  EXPECT_EQ(ResolveScene("/tmp/x.xml"), "/tmp/x.xml");
  EXPECT_EQ(ResolveScene("../../etc/passwd"), "../../etc/passwd");
  EXPECT_FALSE(ShippedScene("/tmp/x.xml").has_value());
}

}  // namespace
}  // namespace hbmpc::model
