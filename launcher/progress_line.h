#pragma once
// `hbmpc run`'s live progress line on stderr: sim time, protocol step, score, real-time factor and
// the planner's milliseconds per iteration, from the task manager's latest status.

#include <string>

#include "hbmpc_msgs/episode_status_t.hpp"
#include "scenario/scenario.h"

namespace hbmpc::launcher {

// elapsed_s: wall seconds since the processes started (the real-time factor is sim time over it).
// On a terminal (tty) the line starts with a carriage return and is redrawn in place; in a log it
// ends with a newline.
std::string ProgressLine(const scenario::Scenario& s, const hbmpc_msgs::episode_status_t& status,
                         double planner_ms, double elapsed_s, bool tty);

}  // namespace hbmpc::launcher
