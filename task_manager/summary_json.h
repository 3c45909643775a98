#pragma once
// summary.json: one episode's result and the run's measurements. Field by field:
//   task, protocol, cost, planner, reward_variant, seed, clock — what ran; episode_id — the
//     episode's number on the bus (every message of the episode carries it);
//   physics_steps_per_reward — the protocol's cadence; episode_steps — the protocol steps the
//     episode may last (its length is episode_steps × physics_steps_per_reward × the timestep);
//   env_steps — protocol steps scored; score — their reward sum; score_per_1000 — the sum scaled
//     to 1000 protocol steps; rewards — every step's reward;
//   terminated_by — time_limit | fell | success | stopped | aborted | diverged; reason;
//   fell, fall_time (s, −1 if never); min_pelvis_height (m: a robot sitting on the floor stays
//   above
//     the 0.2 m fall line); success (Push: the box reached a target); targets_reached;
//   smoothness — mean squared hinge-joint velocity (rad²/s²) over protocol steps, as the paper;
//   wall_seconds, sim_seconds, realtime_factor (sim over wall time while the episode ran);
//   targets_per_minute — Push targets reached per minute of episode;
//   planner_iterations, planner_seconds (planner time in the episode), planner_ms_median,
//     planner_ms_p95 — per planner iteration; planner_ms_median_first_tenth, _last_tenth — over
//     the first and the last tenth of the plans (timing drift; 0 under 20 plans);
//   messages — per channel received, state_gaps — states never received, reward_steps_missed;
//   disturbances — always (zeros without any): {applied, pushes, kicks, largest_impulse (N s),
//     falls_within_3s, largest_impulse_survived (N s)} from the sim's disturbance_t messages of the
//     episode (disturbance_tally.h: a fall within 3 s after one is in [start, start + 3]);
//   git_commit.
// `hbmpc run` adds recording_complete (the logger exited 0: DIR/run.lcmlog holds every message)
// after the task manager has written the file, state_source (truth | estimator: what the planner
// planned from; the score is always the truth's), and on the estimator estimation_error
// (logger/estimation_error.h, from run.lcmlog: the task manager reads the truth only).

#include <nlohmann/json.hpp>
#include <string>

#include "task_manager/config.h"
#include "task_manager/report.h"

namespace hbmpc::task_manager {

nlohmann::json SummaryToJson(const TaskManagerConfig& config, const Episode& episode,
                             const TaskManagerReport& report, const std::string& git_commit);

}  // namespace hbmpc::task_manager
