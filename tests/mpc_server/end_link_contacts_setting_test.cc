// The end_link_contacts planner setting: both planners plan on a copy of the scene whose only
// contacts are the feet and hands (model::KeepEndLinkContacts), the caller's model untouched.

#include <gtest/gtest.h>

#include <map>
#include <stdexcept>
#include <string>

#include "model/model.h"
#include "mpc_server/ilqg/ilqg.h"
#include "mpc_server/planner_factory.h"
#include "mpc_server/sampling/sampling_planner.h"

namespace hbmpc::mpc_server {
namespace {

class EndLinkContactsSetting : public ::testing::Test {
 protected:
  void SetUp() override {
    model_ = model::LoadModel(model::ResolveScene("push"));
    pelvis_geom_ = FirstColliding("pelvis");
    hand_geom_ = FirstColliding("left_elbow_link");
  }
  int FirstColliding(const std::string& body) const {
    const int id = model::RequireId(model_.get(), mjOBJ_BODY, body);
    for (int g = 0; g < model_->ngeom; ++g) {
      if (model_->geom_bodyid[g] == id && model_->geom_contype[g] != 0) return g;
    }
    ADD_FAILURE() << body << " has no colliding geom";
    return 0;
  }
  // Pelvis out of collision, the hand against world and objects only, the caller's model as
  // loaded (contype = conaffinity = 1).
  void ExpectReduced(const mjModel* planning) const {
    EXPECT_EQ(planning->geom_contype[pelvis_geom_], 0);
    EXPECT_EQ(planning->geom_conaffinity[pelvis_geom_], 0);
    EXPECT_EQ(planning->geom_contype[hand_geom_], 0);
    EXPECT_NE(planning->geom_conaffinity[hand_geom_], 0);
    EXPECT_EQ(model_->geom_contype[pelvis_geom_], 1);
    EXPECT_EQ(model_->geom_conaffinity[pelvis_geom_], 1);
  }

  model::ModelPtr model_;
  int pelvis_geom_ = 0;
  int hand_geom_ = 0;
};

TEST_F(EndLinkContactsSetting, IlqgPlansOnTheReducedCopy) {
  ilqg::IlqgSettings settings;
  EXPECT_EQ(ilqg::Ilqg(model_.get(), settings).planning_model()->geom_contype[pelvis_geom_], 1);
  settings.end_link_contacts = true;
  ExpectReduced(ilqg::Ilqg(model_.get(), settings).planning_model());
}

TEST_F(EndLinkContactsSetting, SamplingPlansOnTheReducedCopy) {
  sampling::SamplingSettings settings;
  EXPECT_EQ(sampling::SamplingPlanner(model_.get(), settings)
                .planning_model()
                ->geom_contype[pelvis_geom_],
            1);
  settings.end_link_contacts = true;
  ExpectReduced(sampling::SamplingPlanner(model_.get(), settings).planning_model());
}

TEST_F(EndLinkContactsSetting, FactoryTakesItForBothPlannersAsAnInteger) {
  for (const std::string planner : {"ilqg", "sampling"}) {
    EXPECT_NO_THROW(MakePlanner(planner, model_.get(), {{"end_link_contacts", 1}})) << planner;
    EXPECT_THROW(MakePlanner(planner, model_.get(), {{"end_link_contacts", 0.5}}),
                 std::invalid_argument)
        << planner;
  }
}

}  // namespace
}  // namespace hbmpc::mpc_server
