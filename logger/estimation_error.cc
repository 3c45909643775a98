#include "logger/estimation_error.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <stdexcept>
#include <utility>

#include "model/fingerprint.h"
#include "state/state_check.h"

namespace hbmpc::logger {
namespace {

using hbmpc_msgs::robot_state_t;

constexpr double kDegrees = 180.0 / M_PI;

// Sums of squares and maxima of one figure.
struct Accumulator {
  double sum_sq = 0, max = 0;
  int64_t n = 0;
  void Add(double norm) {
    sum_sq += norm * norm;
    max = std::max(max, norm);
    ++n;
  }
  ErrorFigure Figure() const { return {n > 0 ? std::sqrt(sum_sq / n) : 0.0, max}; }
};

double Norm3(const double* a, const double* b) {
  const double dx = a[0] - b[0], dy = a[1] - b[1], dz = a[2] - b[2];
  return std::sqrt(dx * dx + dy * dy + dz * dz);
}

// The angle (rad) of q⁻¹ p for unit quaternions w x y z: its scalar part is q·p, its vector part
// w_q v_p − w_p v_q − v_q × v_p.
double RelativeAngle(const double* q, const double* p) {
  const double w = q[0] * p[0] + q[1] * p[1] + q[2] * p[2] + q[3] * p[3];
  const double x = q[0] * p[1] - p[0] * q[1] - (q[2] * p[3] - q[3] * p[2]);
  const double y = q[0] * p[2] - p[0] * q[2] - (q[3] * p[1] - q[1] * p[3]);
  const double z = q[0] * p[3] - p[0] * q[3] - (q[1] * p[2] - q[2] * p[1]);
  return 2 * std::atan2(std::sqrt(x * x + y * y + z * z), std::abs(w));
}

// ZYX Euler roll and pitch (rad) of a unit quaternion w x y z.
std::pair<double, double> RollPitch(const double* q) {
  const double w = q[0], x = q[1], y = q[2], z = q[3];
  const double roll = std::atan2(2 * (w * x + y * z), 1 - 2 * (x * x + y * y));
  const double pitch = std::asin(std::clamp(2 * (w * y - z * x), -1.0, 1.0));
  return {roll, pitch};
}

// Trusted estimates and the true state of their episode and physics step, in log order.
struct Matched {
  std::vector<std::pair<const robot_state_t*, const robot_state_t*>> pairs;  // truth, estimate
  int64_t estimates = 0, untrusted = 0, unmatched = 0;
};

Matched Match(const DecodedLog& log, const mjModel* m, const EstimationChannels& channels) {
  const int64_t fingerprint = model::InterfaceFingerprint(m);
  std::map<std::pair<int64_t, int64_t>, const robot_state_t*> truth;
  for (const DecodedEvent& e : log.events) {
    const auto* s = std::get_if<robot_state_t>(&e.message);
    if (!s || e.channel != channels.truth || s->source != robot_state_t::SOURCE_SIM_TRUTH) continue;
    if (!state::CheckState(*s, m, fingerprint).ok()) continue;
    truth.emplace(std::make_pair(s->episode_id, s->physics_step), s);  // the first of a re-send
  }
  Matched out;
  for (const DecodedEvent& e : log.events) {
    const auto* s = std::get_if<robot_state_t>(&e.message);
    if (!s || e.channel != channels.estimate) continue;
    if (!state::CheckState(*s, m, fingerprint).ok()) continue;
    ++out.estimates;
    if (!s->trusted) {
      ++out.untrusted;
      continue;
    }
    const auto it = truth.find({s->episode_id, s->physics_step});
    if (it == truth.end()) {
      ++out.unmatched;
      continue;
    }
    out.pairs.emplace_back(it->second, s);
  }
  return out;
}

}  // namespace

RobotDofs FindRobotDofs(const mjModel* m) {
  if (m->njnt < 1 || m->jnt_type[0] != mjJNT_FREE) {
    throw std::invalid_argument(
        "estimation error: the model's first joint must be the robot's floating base (a free "
        "joint)");
  }
  RobotDofs dofs;
  dofs.base_qpos = m->jnt_qposadr[0];
  dofs.base_dof = m->jnt_dofadr[0];
  const int root = m->body_rootid[m->jnt_bodyid[0]];
  for (int j = 1; j < m->njnt; ++j) {
    if (m->body_rootid[m->jnt_bodyid[j]] != root) continue;  // another tree: the Push box
    const int ndof = m->jnt_type[j] == mjJNT_FREE ? 6 : (m->jnt_type[j] == mjJNT_BALL ? 3 : 1);
    for (int k = 0; k < ndof; ++k) dofs.joint_dofs.push_back(m->jnt_dofadr[j] + k);
  }
  return dofs;
}

std::optional<EstimationError> EstimationErrorFromLog(const DecodedLog& log, const mjModel* m,
                                                      const EstimationChannels& channels) {
  const Matched matched = Match(log, m, channels);
  if (matched.estimates == 0) return std::nullopt;
  const RobotDofs dofs = FindRobotDofs(m);
  Accumulator position, height, orientation, linear, angular, joints;
  for (const auto& [t, e] : matched.pairs) {
    const double* p = t->qpos.data() + dofs.base_qpos;
    const double* p_hat = e->qpos.data() + dofs.base_qpos;
    position.Add(Norm3(p_hat, p));
    height.Add(std::abs(p_hat[2] - p[2]));
    orientation.Add(kDegrees * RelativeAngle(p + 3, p_hat + 3));
    const double* v = t->qvel.data() + dofs.base_dof;
    const double* v_hat = e->qvel.data() + dofs.base_dof;
    linear.Add(Norm3(v_hat, v));
    angular.Add(Norm3(v_hat + 3, v + 3));
    for (const int d : dofs.joint_dofs) joints.Add(std::abs(e->qvel[d] - t->qvel[d]));
  }
  EstimationError out;
  out.estimates = matched.estimates;
  out.untrusted = matched.untrusted;
  out.unmatched = matched.unmatched;
  out.matched = static_cast<int64_t>(matched.pairs.size());
  out.base_position_m = position.Figure();
  out.base_height_m = height.Figure();
  out.orientation_deg = orientation.Figure();
  out.base_linear_velocity_mps = linear.Figure();
  out.base_angular_velocity_radps = angular.Figure();
  out.joint_velocity_radps = joints.Figure();
  return out;
}

EstimationTrace EstimationTraceFromLog(const DecodedLog& log, const mjModel* m, size_t max_points,
                                       const EstimationChannels& channels) {
  const Matched matched = Match(log, m, channels);
  EstimationTrace out;
  if (matched.pairs.empty()) return out;
  const RobotDofs dofs = FindRobotDofs(m);
  const size_t n = matched.pairs.size();
  const size_t points = std::min(n, std::max<size_t>(max_points, 1));
  for (size_t i = 0; i < points; ++i) {
    // Evenly spaced over the matched steps, the first and the last among them.
    const size_t k = points == 1 ? 0 : i * (n - 1) / (points - 1);
    const auto& [t, e] = matched.pairs[k];
    out.time.push_back(t->time);
    out.height_true.push_back(t->qpos[dofs.base_qpos + 2]);
    out.height_estimate.push_back(e->qpos[dofs.base_qpos + 2]);
    out.vx_true.push_back(t->qvel[dofs.base_dof]);
    out.vx_estimate.push_back(e->qvel[dofs.base_dof]);
    const auto [roll, pitch] = RollPitch(t->qpos.data() + dofs.base_qpos + 3);
    const auto [roll_hat, pitch_hat] = RollPitch(e->qpos.data() + dofs.base_qpos + 3);
    out.roll_true.push_back(kDegrees * roll);
    out.roll_estimate.push_back(kDegrees * roll_hat);
    out.pitch_true.push_back(kDegrees * pitch);
    out.pitch_estimate.push_back(kDegrees * pitch_hat);
  }
  return out;
}

nlohmann::json ToJson(const EstimationError& e) {
  auto figure = [](const ErrorFigure& f) { return nlohmann::json{{"rms", f.rms}, {"max", f.max}}; };
  return {{"estimates", e.estimates},
          {"untrusted", e.untrusted},
          {"unmatched", e.unmatched},
          {"matched", e.matched},
          {"base_position_m", figure(e.base_position_m)},
          {"base_height_m", figure(e.base_height_m)},
          {"orientation_deg", figure(e.orientation_deg)},
          {"base_linear_velocity_mps", figure(e.base_linear_velocity_mps)},
          {"base_angular_velocity_radps", figure(e.base_angular_velocity_radps)},
          {"joint_velocity_radps", figure(e.joint_velocity_radps)}};
}

nlohmann::json ToJson(const EstimationTrace& t) {
  return {{"time", t.time},
          {"height_true", t.height_true},
          {"height_estimate", t.height_estimate},
          {"vx_true", t.vx_true},
          {"vx_estimate", t.vx_estimate},
          {"roll_true", t.roll_true},
          {"roll_estimate", t.roll_estimate},
          {"pitch_true", t.pitch_true},
          {"pitch_estimate", t.pitch_estimate}};
}

}  // namespace hbmpc::logger
