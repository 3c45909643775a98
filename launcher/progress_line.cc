#include "launcher/progress_line.h"

#include <cstdio>

namespace hbmpc::launcher {

std::string ProgressLine(const scenario::Scenario& s, const hbmpc_msgs::episode_status_t& status,
                         double planner_ms, double elapsed_s, bool tty) {
  const double sim_t = static_cast<double>(status.utime) * 1e-6;
  char line[512];
  std::snprintf(line, sizeof(line),
                "%s[%s %s %s] t %.2f s  step %lld/%lld  score %.1f  rtf %.2f  planner %.1f ms%s",
                tty ? "\r" : "", s.task.c_str(), s.planner.c_str(), s.clock.c_str(), sim_t,
                static_cast<long long>(status.env_step),
                static_cast<long long>(status.num_env_steps), status.score, sim_t / elapsed_s,
                planner_ms, tty ? "   " : "\n");
  return line;
}

}  // namespace hbmpc::launcher
