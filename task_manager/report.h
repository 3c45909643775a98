#pragma once
// The episode's outcome and the run's measurements as the task manager accounts them
// (summary.json's fields, summary_json.h). Apart from the loop (server.h): the logger's report from
// a log fills the same struct, and the checkpoint saves it.

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "hbmpc_msgs/disturbance_t.hpp"
#include "hbmpc_msgs/planner_status_t.hpp"
#include "task_manager/disturbance_tally.h"

namespace hbmpc::task_manager {

struct TaskManagerReport {
  bool carried_out = false;  // false: the episode could not be run (see reason)
  std::string reason;
  double wall_seconds = 0;
  double sim_seconds = 0;
  double realtime_factor = 0;
  std::vector<double> planner_ms;  // iteration_ms of every planner status
  int64_t planner_iterations = 0;
  double planner_seconds = 0;  // planner time in the episode: Σ iterations × iteration_ms
  std::string planner;
  std::map<std::string, int64_t> messages;  // received per channel
  int64_t state_gaps = 0;                   // states never received (sequence-number gaps)
  // The sim's disturbance_t of the episode.
  std::vector<DisturbanceRecord> disturbances;

  // Accounts one planner status received during the episode (the task manager online and the
  // logger's report from a log both call this).
  void AddPlannerStatus(const hbmpc_msgs::planner_status_t& msg);
  // Accounts one disturbance of the episode, already checked (episode id, CheckMessage); a repeat
  // of one accounted (the same source and source_index: a duplicated datagram) is ignored.
  void AddDisturbance(const hbmpc_msgs::disturbance_t& msg);
};

}  // namespace hbmpc::task_manager
