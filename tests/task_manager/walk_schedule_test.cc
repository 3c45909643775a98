// Walk goal schedules: the text form, validation, and which goal is in force when.

#include "task_manager/walk_schedule.h"

#include <gtest/gtest.h>

#include <numbers>
#include <stdexcept>
#include <string>

namespace hbmpc::task_manager {
namespace {

std::string ErrorOf(const std::string& text) {
  try {
    ParseWalkSchedule(text);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(WalkSchedule, ParsesTheTextFormAndFormatsItBack) {
  const auto s = ParseWalkSchedule("0:1:0,8:0.6:30,16.5:1.2:-45");
  ASSERT_EQ(s.size(), 3u);
  EXPECT_EQ(s[1].from_time, 8.0);
  EXPECT_EQ(s[1].speed, 0.6);
  EXPECT_EQ(s[1].direction_deg, 30.0);
  EXPECT_EQ(s[2].from_time, 16.5);
  EXPECT_EQ(s[2].direction_deg, -45.0);
  EXPECT_DOUBLE_EQ(s[1].direction_rad(), std::numbers::pi / 6);
  EXPECT_EQ(FormatWalkSchedule(s), "0:1:0,8:0.6:30,16.5:1.2:-45");
  // Numbers that need all 17 digits survive the round trip.
  const std::vector<WalkGoal> exact = {{0, 0.1 + 0.2, 1.0 / 3.0}};
  const auto back = ParseWalkSchedule(FormatWalkSchedule(exact));
  EXPECT_EQ(back[0].speed, exact[0].speed);
  EXPECT_EQ(back[0].direction_deg, exact[0].direction_deg);
}

TEST(WalkSchedule, RefusesMalformedEntriesNamingThem) {
  EXPECT_NE(ErrorOf("").find("expected TIME:SPEED:DIRECTION"), std::string::npos);
  EXPECT_NE(ErrorOf("0:1").find("'0:1'"), std::string::npos);
  EXPECT_NE(ErrorOf("0:1:0:4").find("'0:1:0:4'"), std::string::npos);
  EXPECT_NE(ErrorOf("0:fast:0").find("speed 'fast'"), std::string::npos);
  EXPECT_NE(ErrorOf("0:1:0,").find("expected"), std::string::npos);
  EXPECT_NE(ErrorOf("1:1:0").find("must start at time 0"), std::string::npos);
  EXPECT_NE(ErrorOf("0:1:0,5:1:0,5:2:0").find("increase strictly"), std::string::npos);
  EXPECT_NE(ErrorOf("0:0:0").find("speed must lie in (0, 10]"), std::string::npos);
  EXPECT_NE(ErrorOf("0:11:0").find("speed"), std::string::npos);
  EXPECT_NE(ErrorOf("0:1:nan").find("direction must be finite"), std::string::npos);
  EXPECT_THROW(ValidateWalkSchedule({}), std::invalid_argument);
}

TEST(WalkSchedule, TheLastEntryThatHasStartedIsInForce) {
  const auto s = ParseWalkSchedule("0:1:0,8:0.6:30,16:1:0");
  EXPECT_EQ(WalkGoalIndexAt(s, -1.0), 0);
  EXPECT_EQ(WalkGoalIndexAt(s, 0.0), 0);
  EXPECT_EQ(WalkGoalIndexAt(s, 7.999), 0);
  EXPECT_EQ(WalkGoalIndexAt(s, 8.0), 1);
  EXPECT_EQ(WalkGoalIndexAt(s, 15.0), 1);
  EXPECT_EQ(WalkGoalIndexAt(s, 16.0), 2);
  EXPECT_EQ(WalkGoalIndexAt(s, 1e9), 2);
}

}  // namespace
}  // namespace hbmpc::task_manager
