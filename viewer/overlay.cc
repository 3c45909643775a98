#include "viewer/overlay.h"

#include <cstdio>

namespace hbmpc::viewer {
namespace {

std::string Format(const char* format, double value) {
  char buffer[64];
  std::snprintf(buffer, sizeof(buffer), format, value);
  return buffer;
}

std::string PhaseText(const hbmpc_msgs::episode_status_t& s) {
  using hbmpc_msgs::episode_status_t;
  switch (s.phase) {
    case episode_status_t::PHASE_IDLE:
      return "idle";
    case episode_status_t::PHASE_RUNNING:
      return "running";
    default:
      break;
  }
  switch (s.ended_by) {
    case episode_status_t::ENDED_TIME_LIMIT:
      return "ended: time limit";
    case episode_status_t::ENDED_FELL:
      return "ended: fell";
    case episode_status_t::ENDED_SUCCESS:
      return "ended: success";
    case episode_status_t::ENDED_STOPPED:
      return "ended: stopped";
    case episode_status_t::ENDED_ABORTED:
      return "ended: aborted";
    case episode_status_t::ENDED_DIVERGED:
      return "ended: diverged";
    default:
      return "ended";
  }
}

}  // namespace

double RealtimeFactor(const hbmpc_msgs::robot_state_t& earlier,
                      const hbmpc_msgs::robot_state_t& later) {
  const double wall =
      1e-6 * static_cast<double>(later.publish_wall_utime - earlier.publish_wall_utime);
  const double sim = later.time - earlier.time;
  if (wall <= 0 || sim <= 0) return -1;
  return sim / wall;
}

Overlay MakeOverlay(const OverlayFacts& f) {
  Overlay o;
  auto row = [&](const std::string& title, const std::string& value) {
    o.titles += (o.titles.empty() ? "" : "\n") + title;
    o.values += (o.values.empty() ? "" : "\n") + value;
  };
  if (f.status != nullptr) {
    row("task", f.status->task + " (" + f.status->protocol + ")");
    const std::string planner = !f.status->planner.empty() ? f.status->planner
                                : !f.plan_planner.empty()  ? f.plan_planner
                                                           : "?";
    row("method", planner + "/" + f.status->cost);
  } else {
    row("task", "(no episode status yet)");
  }
  if (f.state != nullptr) row("time", Format("%.2f s", f.state->time));
  if (f.status != nullptr) {
    row("score", Format("%.1f", f.status->score) + " after " + std::to_string(f.status->env_step) +
                     "/" + std::to_string(f.status->num_env_steps) + " steps");
    row("episode", PhaseText(*f.status));
  }
  row("realtime", f.realtime_factor < 0 ? "-" : Format("%.2fx", f.realtime_factor));
  row("planner", f.planner_status == nullptr
                     ? "-"
                     : Format("%.1f ms/iteration", f.planner_status->iteration_ms));
  return o;
}

}  // namespace hbmpc::viewer
