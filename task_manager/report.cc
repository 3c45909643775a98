#include "task_manager/report.h"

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

}  // namespace hbmpc::task_manager
