// model::KeepEndLinkContacts: which geom pairs MuJoCo's collision still reports, on a hand-built
// scene where every pair overlaps and on the H1 Push scene at its home pose.

#include "model/planning_contacts.h"

#include <gtest/gtest.h>

#include <set>
#include <string>
#include <utility>

#include "model/model.h"
#include "tests/plan/test_models.h"

namespace hbmpc::model {
namespace {

// Every geom overlaps every other around the origin; filterparent off, so that parent and child
// links would collide too. A three-link arm with two leaves ("foot", "hand"), a free box, a
// static table body and the floor.
constexpr char kOverlappingScene[] = R"(
<mujoco>
  <option><flag filterparent="disable" gravity="disable"/></option>
  <worldbody>
    <geom name="floor" type="plane" size="1 1 0.1"/>
    <geom name="decor" type="sphere" size="0.05" pos="0 0 0.05" contype="0" conaffinity="0"/>
    <body name="table"><geom name="table_top" type="box" size="0.2 0.2 0.05" pos="0 0 0.05"/></body>
    <body name="box" pos="0 0 0.05">
      <freejoint/>
      <geom name="box_geom" type="box" size="0.05 0.05 0.05"/>
    </body>
    <body name="base" pos="0 0 0.05">
      <freejoint/>
      <geom name="base_geom" type="sphere" size="0.1"/>
      <body name="upper">
        <joint type="hinge" axis="0 1 0"/>
        <geom name="upper_geom" type="sphere" size="0.1"/>
        <body name="foot">
          <joint type="hinge" axis="0 1 0"/>
          <geom name="foot_geom" type="sphere" size="0.1"/>
        </body>
      </body>
      <body name="hand">
        <joint type="hinge" axis="1 0 0"/>
        <geom name="hand_geom" type="sphere" size="0.1"/>
      </body>
    </body>
  </worldbody>
</mujoco>)";

using Pair = std::pair<std::string, std::string>;

// The geom pairs in contact at qpos0, or at a keyframe.
std::set<Pair> ContactPairs(const mjModel* m, const char* keyframe = nullptr) {
  DataPtr d = MakeData(m);
  if (keyframe) mj_resetDataKeyframe(m, d.get(), RequireId(m, mjOBJ_KEY, keyframe));
  mj_forward(m, d.get());
  std::set<Pair> pairs;
  for (int i = 0; i < d->ncon; ++i) {
    std::string a = mj_id2name(m, mjOBJ_GEOM, d->contact[i].geom1);
    std::string b = mj_id2name(m, mjOBJ_GEOM, d->contact[i].geom2);
    if (b < a) std::swap(a, b);
    pairs.insert({a, b});
  }
  return pairs;
}

TEST(KeepEndLinkContacts, KeepsEndLinksAgainstWorldAndObjectsAndObjectsAgainstWorld) {
  plan::testing::ModelPtr m = plan::testing::LoadXmlString(kOverlappingScene);
  // Before: the robot's links touch each other and everything else.
  const std::set<Pair> before = ContactPairs(m.get());
  EXPECT_TRUE(before.count({"base_geom", "upper_geom"}));
  EXPECT_TRUE(before.count({"base_geom", "floor"}));
  EXPECT_TRUE(before.count({"foot_geom", "hand_geom"}));

  const PlanningContactCounts counts = KeepEndLinkContacts(m.get());
  EXPECT_EQ(counts.end_link_geoms, 2);  // foot, hand
  EXPECT_EQ(counts.silenced_geoms, 2);  // base, upper
  const std::set<Pair> expected = {{"floor", "foot_geom"},     {"foot_geom", "table_top"},
                                   {"box_geom", "foot_geom"},  {"floor", "hand_geom"},
                                   {"hand_geom", "table_top"}, {"box_geom", "hand_geom"},
                                   {"box_geom", "floor"},      {"box_geom", "table_top"}};
  EXPECT_EQ(ContactPairs(m.get()), expected);
  // A geom that never collided stays out.
  const int decor = RequireId(m.get(), mjOBJ_GEOM, "decor");
  EXPECT_EQ(m->geom_contype[decor], 0);
  EXPECT_EQ(m->geom_conaffinity[decor], 0);
}

TEST(KeepEndLinkContacts, H1PushSceneKeepsFeetHandsBoxAndTable) {
  ModelPtr m = LoadModel(ResolveScene("push"));
  const std::set<Pair> full = ContactPairs(m.get(), "home");
  const PlanningContactCounts counts = KeepEndLinkContacts(m.get());
  // The H1's leaves are its ankle and elbow links: one sole box each, one forearm capsule each.
  EXPECT_EQ(counts.end_link_geoms, 4);
  EXPECT_EQ(counts.silenced_geoms, 16);
  for (const std::string link :
       {"left_ankle_link", "right_ankle_link", "left_elbow_link", "right_elbow_link"}) {
    const int body = RequireId(m.get(), mjOBJ_BODY, link);
    for (int g = 0; g < m->ngeom; ++g) {
      if (m->geom_bodyid[g] != body || m->geom_conaffinity[g] == 0) continue;
      EXPECT_EQ(m->geom_contype[g], 0) << link;  // never against another robot geom
    }
  }
  // At home the soles stand on the floor and the box rests on the table: the same contacts as
  // the full model, which has no self-contact there either.
  const std::set<Pair> reduced = ContactPairs(m.get(), "home");
  EXPECT_EQ(reduced, full);
  EXPECT_TRUE(reduced.count({"floor", "left_foot_sole"}));
  EXPECT_TRUE(reduced.count({"floor", "right_foot_sole"}));
  EXPECT_TRUE(reduced.count({"box_geom", "table_top"}));
}

}  // namespace
}  // namespace hbmpc::model
