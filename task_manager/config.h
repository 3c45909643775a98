#pragma once
// What a task manager is told to run (its flags, resolved). Apart from the loop (server.h) so that
// those who score an episode without a bus — the logger's report from a log, the checkpoint, the
// summary — do not include it.

#include <cstdint>
#include <map>
#include <string>
#include <string_view>
#include <vector>

#include "task_manager/episode.h"

namespace hbmpc::task_manager {

struct TaskManagerConfig {
  EpisodeConfig episode;
  int64_t episode_id = 1;
  std::string keyframe = "home";
  double reset_noise = 0.01;
  std::string cost = "shaped";                         // sent to the planner with the reset
  std::map<std::string, double> cost_parameters;       // likewise, e.g. "weight.posture"
  std::string clock = "lockstep";                      // the sim's clock, for the report
  double physics_timestep = 0.002;                     // the scene's (s), for rates per minute
  std::vector<std::string> wait_for = {"sim_server"};  // processes that must be up first
  double ready_timeout_s = 30;
  double heartbeat_period_s = 0.5;
  std::string checkpoint_path;  // empty: no checkpoint, a restart starts a new episode
};

// Whether a --wait-for process is a planner, which the task manager re-sends the episode
// definition (cost parameters, goals) when it comes up mid-episode. The system's other roles are
// not: sim_server, state_estimator (an estimate is not a plan), logger, viewer and task_manager;
// any other name is, so that a stand-in planner (scripted_planner) or a lab's own is told too.
inline bool IsPlannerProcess(std::string_view process) {
  for (const std::string_view other :
       {"sim_server", "state_estimator", "logger", "viewer", "task_manager"}) {
    if (process == other) return false;
  }
  return true;
}

}  // namespace hbmpc::task_manager
