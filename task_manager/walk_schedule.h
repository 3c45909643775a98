#pragma once
// Walk goals that change during an extended episode: from each entry's time on, the robot should
// walk at its speed in its direction. The task manager scores each protocol step against the goal
// in force at that state's sim time and announces every change to the planner (SET_TARGET), which
// plans for it from its next plan on.
//
// Text form (the task manager's --walk-schedule flag), entries separated by commas:
//   "TIME:SPEED:DIRECTION,..."   e.g. "0:1:0,8:0.6:30,16:1:0"
// TIME in s from the reset, SPEED in m/s, DIRECTION in degrees counter-clockwise from world x.

#include <string>
#include <vector>

namespace hbmpc::task_manager {

struct WalkGoal {
  double from_time = 0;      // s of sim time from the reset
  double speed = 1.0;        // m/s, > 0
  double direction_deg = 0;  // degrees, counter-clockwise from world x

  double direction_rad() const;
};

// Throws std::invalid_argument naming the entry, unless: at least one entry, the first at time 0,
// times finite and strictly increasing, speeds finite in (0, 10], directions finite.
void ValidateWalkSchedule(const std::vector<WalkGoal>& schedule);

// The entry in force at `time` (the last whose from_time ≤ time; the first before 0). The schedule
// must be valid.
int WalkGoalIndexAt(const std::vector<WalkGoal>& schedule, double time);

// The text form above; Parse validates and throws std::invalid_argument
// quoting the bad entry and the expected form.
std::vector<WalkGoal> ParseWalkSchedule(const std::string& text);
std::string FormatWalkSchedule(const std::vector<WalkGoal>& schedule);

}  // namespace hbmpc::task_manager
