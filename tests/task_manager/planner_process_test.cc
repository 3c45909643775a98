// Which --wait-for processes the task manager takes for planners (re-sent the episode definition
// when they come up mid-episode).

#include <gtest/gtest.h>

#include "task_manager/config.h"

namespace hbmpc::task_manager {
namespace {

TEST(IsPlannerProcess, TheSystemsOtherRolesAreNotPlanners) {
  for (const char* other : {"sim_server", "state_estimator", "logger", "viewer", "task_manager"}) {
    EXPECT_FALSE(IsPlannerProcess(other)) << other;
  }
}

TEST(IsPlannerProcess, AnyOtherNameIsAPlanner) {
  EXPECT_TRUE(IsPlannerProcess("mpc_server"));
  EXPECT_TRUE(IsPlannerProcess("scripted_planner"));
  EXPECT_TRUE(IsPlannerProcess("lab_planner"));
  // Names are compared whole: a prefix or a variant of a role is not that role.
  EXPECT_TRUE(IsPlannerProcess("state_estimator_planner"));
  EXPECT_TRUE(IsPlannerProcess("sim"));
}

}  // namespace
}  // namespace hbmpc::task_manager
