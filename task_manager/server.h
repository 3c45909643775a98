#pragma once
// task_manager's loop on the bus: it owns the episode. It waits until the processes it needs are
// up, resets and starts the sim, scores the state stream with an Episode, re-spawns targets, ends
// the episode (time limit, fall, success, a silent or diverged sim), stops the sim, and reports.
// Every state that awaits a plan is acknowledged with an episode status (after any command it
// causes), so a lockstep sim run with --wait-for-episode-status applies those commands at a
// deterministic step.
// It scores the sim's true state only: it reads the state channel (HBMPC_STATE, the sim's; never
// the estimate's HBMPC_STATE_ESTIMATE, which `hbmpc run` gives only the planner) and rejects a
// state whose source is not SOURCE_SIM_TRUTH (state_rejected_not_truth). Of the --wait-for
// processes, the planners (IsPlannerProcess in config.h: all but sim_server, state_estimator,
// logger, viewer and task_manager) are re-sent the episode definition when they come up
// mid-episode.
//
// Restarting the task manager (checkpoint_path, the --checkpoint flag; `hbmpc run` passes
// OUT/checkpoint.json). Order at each state:
//   score it → send the commands it causes (targets, walk goals) → write the checkpoint →
//   publish its status → (STOP, if it ended the episode).
// The checkpoint (checkpoint.h) is also written once the sim shows the reset, before START. A task
// manager started with an existing checkpoint of its episode id resumes instead of resetting: it
// restores the Episode and the report, sends START (a no-op for a running sim) and the episode
// definition for the planners, and goes on scoring the state stream from the state after the last
// one saved. If the checkpoint says the episode ended, it sends STOP and reports it again. In
// lockstep with --wait-for-episode-status nothing is lost: the sim stops at every boundary until a
// status acknowledges it, and re-sends the awaited state every heartbeat period, so the restarted
// task manager either acknowledges a state it had already saved (killed between checkpoint and
// status) or scores it (killed before the checkpoint; its commands are sent again, which is
// idempotent). This holds when every protocol step is a boundary (the sim's --plan-every divides
// --physics-steps-per-reward: not so for the paper protocol's reward at every physics step with
// plan_every 10); the score and rewards are then exactly those of a run without the restart. Not
// exact: planner statistics and message counts miss what arrived after the last checkpoint and
// while the task manager was down, state_gaps counts the states published meanwhile, and
// wall_seconds leaves out the downtime. Under the realtime clock
// the sim does not wait: protocol steps passed while the task manager was down are missed
// (reward_steps_missed), the rest resumes. A checkpoint of another episode id is overwritten (a new
// episode starts); one of the same id but another task, protocol, seed, length or walk goals is
// refused with the differing fields. An episode ended by a signal (stopped) or aborted keeps its
// last scored checkpoint, so a restart continues it.
//
// Restarted planners: a planner process (one named in wait_for, other than sim_server) whose
// heartbeat shows a pid not seen before, once the episode is defined, is sent the episode
// definition again — a SET_TARGET with the task, cost variant, cost parameters and walk goal, and
// no target (NaN, so the sim moves nothing) — since RESET alone carries the cost parameters.

#include <mujoco/mujoco.h>

#include <cstdint>
#include <map>
#include <memory>
#include <string>

#include "bus/bus.h"
#include "bus/channels.h"
#include "bus/heartbeat.h"
#include "hbmpc_msgs/disturbance_t.hpp"
#include "hbmpc_msgs/heartbeat_t.hpp"
#include "hbmpc_msgs/planner_status_t.hpp"
#include "hbmpc_msgs/robot_state_t.hpp"
#include "task_manager/config.h"
#include "task_manager/episode.h"
#include "task_manager/report.h"

namespace hbmpc::task_manager {

class CheckpointWriter;  // checkpoint.h

class TaskManager {
 public:
  TaskManager(TaskManagerConfig config, bus::Channels channels, bus::Bus* bus, const mjModel* m);
  ~TaskManager();

  // Runs one episode. Returns the process exit code: 0 when the episode ran (a fall is a result),
  // 1 when it could not be carried out or was aborted.
  int Run();

  const Episode& episode() const { return episode_; }
  const TaskManagerReport& report() const { return report_; }

 private:
  void OnState(const hbmpc_msgs::robot_state_t& msg);
  void OnHeartbeat(const hbmpc_msgs::heartbeat_t& msg);
  void OnPlannerStatus(const hbmpc_msgs::planner_status_t& msg);
  void OnDisturbance(const hbmpc_msgs::disturbance_t& msg);
  // goal_time: the sim time of the state that changed the goals (SET_TARGET). RESET and
  // with_parameters carry the cost parameters.
  void SendCommand(int8_t command, const std::array<double, 3>* target = nullptr,
                   double goal_time = 0, bool with_parameters = false);
  // The episode definition again, for a planner that missed the RESET.
  void AnnounceEpisode();
  bool IsPlanner(const std::string& process) const;
  // Restores the episode from config_.checkpoint_path if it holds this episode id.
  void LoadCheckpoint();
  void SaveCheckpoint();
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
  bool defined_ = false;  // a RESET (or a resume) has told the planners the episode
  bool resumed_ = false;
  double resumed_wall_seconds_ = 0;
  int64_t last_state_seq_ = -1;
  double first_state_time_ = -1, last_state_time_ = -1;
  double started_wall_s_ = 0;
  std::unique_ptr<CheckpointWriter> checkpoint_;  // with checkpoint_path
};

}  // namespace hbmpc::task_manager
