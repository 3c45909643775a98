#include "task_manager/report.h"

#include <algorithm>
#include <cmath>

namespace hbmpc::task_manager {

void TaskManagerReport::AddPlannerStatus(const hbmpc_msgs::planner_status_t& msg) {
  ++messages["planner_status"];
  planner = msg.planner;
  planner_iterations += msg.iterations;
  if (std::isfinite(msg.iteration_ms)) {
    planner_ms.push_back(msg.iteration_ms);
    planner_seconds += 1e-3 * msg.iteration_ms * msg.iterations;
  }
}

void TaskManagerReport::AddDisturbance(const hbmpc_msgs::disturbance_t& msg) {
  const bool seen = std::any_of(disturbances.begin(), disturbances.end(), [&](const auto& d) {
    return d.source == msg.source && d.source_index == msg.source_index;
  });
  if (seen) return;
  ++messages["disturbance"];
  disturbances.push_back({.kind = msg.kind,
                          .source = msg.source,
                          .source_index = msg.source_index,
                          .start_time = msg.start_time,
                          .impulse = msg.impulse});
}

}  // namespace hbmpc::task_manager
