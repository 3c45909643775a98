#pragma once
// task_manager's loop on the bus: it owns the episode. It waits until the processes it needs are
// up, resets and starts the sim, scores the state stream with an Episode, re-spawns targets, ends
// the episode (time limit, fall, success, a silent or diverged sim), stops the sim, and reports.
// Every state that awaits a plan is acknowledged with an episode status (after any command it
// causes), so a lockstep sim run with --wait-for-episode-status applies those commands at a
// deterministic step.

#include <mujoco/mujoco.h>

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "bus/bus.h"
#include "bus/channels.h"
#include "bus/heartbeat.h"
#include "hbmpc_msgs/heartbeat_t.hpp"
#include "hbmpc_msgs/planner_status_t.hpp"
#include "hbmpc_msgs/robot_state_t.hpp"
#include "task_manager/episode.h"

namespace hbmpc::task_manager {

struct TaskManagerConfig {
  EpisodeConfig episode;
  int64_t episode_id = 1;
  std::string keyframe = "home";
  double reset_noise = 0.01;
  std::string cost = "shaped";   // sent to the planner with the reset
  std::map<std::string, double> cost_parameters;  // likewise, e.g. "weight.posture"
  std::string clock = "lockstep";  // the sim's clock, for the report
  double physics_timestep = 0.002;  // the scene's (s), for rates per minute
  std::vector<std::string> wait_for = {"sim_server"};  // processes that must be up first
  double ready_timeout_s = 30;
  double heartbeat_period_s = 0.5;
};

// The episode's outcome and the run's measurements (summary.json's fields).
struct TaskManagerReport {
  bool carried_out = false;  // false: the episode could not be run (see reason)
  std::string reason;
  double wall_seconds = 0;
  double sim_seconds = 0;
  double realtime_factor = 0;
  std::vector<double> planner_ms;  // iteration_ms of every planner status
  int64_t planner_iterations = 0;
  double planner_seconds = 0;      // planner time in the episode: Σ iterations × iteration_ms
  std::string planner;
  std::map<std::string, int64_t> messages;  // received per channel
  int64_t state_gaps = 0;                   // states never received (sequence-number gaps)

  // Accounts one planner status received during the episode (the task manager online and the
  // logger's report from a log both call this).
  void AddPlannerStatus(const hbmpc_msgs::planner_status_t& msg);
};

class TaskManager {
 public:
  TaskManager(TaskManagerConfig config, bus::Channels channels, bus::Bus* bus, const mjModel* m);

  // Runs one episode. Returns the process exit code: 0 when the episode ran (a fall is a result),
  // 1 when it could not be carried out or was aborted.
  int Run();

  const Episode& episode() const { return episode_; }
  const TaskManagerReport& report() const { return report_; }

 private:
  void OnState(const hbmpc_msgs::robot_state_t& msg);
  void OnHeartbeat(const hbmpc_msgs::heartbeat_t& msg);
  void OnPlannerStatus(const hbmpc_msgs::planner_status_t& msg);
  // goal_time: the sim time of the state that changed the goals (SET_TARGET).
  void SendCommand(int8_t command, const std::array<double, 3>* target = nullptr,
                   double goal_time = 0);
  void PublishStatus(int64_t state_seq, int64_t state_utime);
  bool WaitForProcesses();
  bool SimSilent() const;

  TaskManagerConfig config_;
  bus::Channels channels_;
  bus::Bus* bus_;
  const mjModel* model_;
  int64_t fingerprint_;
  Episode episode_;
  bus::Heartbeat heartbeat_;
  bus::RateLimitedLog log_;
  TaskManagerReport report_;

  std::map<std::string, hbmpc_msgs::heartbeat_t> heartbeats_;
  std::map<std::string, double> heartbeat_seen_s_;  // monotonic time of each process's last one
  bool reset_seen_ = false;
  bool started_ = false;
  int64_t last_state_seq_ = -1;
  double first_state_time_ = -1, last_state_time_ = -1;
  double started_wall_s_ = 0;
};

}  // namespace hbmpc::task_manager
