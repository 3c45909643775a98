#pragma once
// How far a state estimator's estimates were from the sim's truth over a recorded run: the
// estimates (robot_state_t on HBMPC_STATE_ESTIMATE, source SOURCE_ESTIMATE) matched to the true
// states (HBMPC_STATE, source SOURCE_SIM_TRUTH) of the same episode and physics step. What
// `logger report` and summary.json give as estimation_error, and the trace the eval report plots.
// Links no planner code: it reads logs only.
//
// Only trusted estimates are measured (an untrusted one is planned from by nothing; they are
// counted). Per matched step, on the robot's floating base (the model's first joint, a free joint)
// and its own joints (those of the base's kinematic tree; the Push box is not the robot's):
//   base position      |p̂ − p| (m, world);     base height |ẑ − z| (m);
//   orientation        the angle of the rotation from the true to the estimated base frame,
//                      2 atan2(|v|, |w|) of q⁻¹ q̂ (degrees, in [0, 180]);
//   linear velocity    |v̂ − v| (m/s, world, qvel[0:3]);
//   angular velocity   |ω̂ − ω| (rad/s, base frame, qvel[3:6]);
//   joint velocity     per joint (rad/s).
// Each figure's RMS (the square root of the mean of the squared per-step norm; for the joints, of
// the mean over steps and joints) and its maximum over the steps.

#include <mujoco/mujoco.h>

#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "bus/channels.h"
#include "logger/decoded_log.h"

namespace hbmpc::logger {

struct ErrorFigure {
  double rms = 0;
  double max = 0;
};

struct EstimationError {
  int64_t estimates = 0;  // estimate messages of the log (trusted or not, matched or not)
  int64_t untrusted = 0;  // of them not trusted: left out
  int64_t unmatched = 0;  // trusted, but no true state of their episode and physics step
  int64_t matched = 0;    // measured
  ErrorFigure base_position_m, base_height_m, orientation_deg, base_linear_velocity_mps,
      base_angular_velocity_radps, joint_velocity_radps;
};

// Estimate against truth at matched steps, thinned to at most max_points evenly spaced ones,
// for plots: sim time (s); base height (m); base forward velocity, world x (m/s); roll and pitch
// (degrees, of the base's ZYX Euler angles).
struct EstimationTrace {
  std::vector<double> time, height_true, height_estimate, vx_true, vx_estimate, roll_true,
      roll_estimate, pitch_true, pitch_estimate;
};

struct EstimationChannels {
  std::string truth = bus::Channels{}.state;
  std::string estimate = bus::kStateEstimateChannel;
};

// Which of the model's dofs are the robot's: the base's free joint (its dof address) and the
// velocity addresses of the other joints in its kinematic tree. Throws std::invalid_argument when
// the model's first joint is not a free joint.
struct RobotDofs {
  int base_qpos = 0, base_dof = 0;
  std::vector<int> joint_dofs;
};
RobotDofs FindRobotDofs(const mjModel* m);

// nullopt when the log has no estimate; otherwise the figures over the matched steps (all zero
// when none matched). States that fail state::CheckState against m are left out.
std::optional<EstimationError> EstimationErrorFromLog(const DecodedLog& log, const mjModel* m,
                                                      const EstimationChannels& channels = {});
EstimationTrace EstimationTraceFromLog(const DecodedLog& log, const mjModel* m,
                                       size_t max_points = 1000,
                                       const EstimationChannels& channels = {});

// {"estimates", "untrusted", "unmatched", "matched", "base_position_m": {"rms", "max"}, ...}
nlohmann::json ToJson(const EstimationError& e);
// {"time": [...], "height_true": [...], ...}
nlohmann::json ToJson(const EstimationTrace& t);

}  // namespace hbmpc::logger
