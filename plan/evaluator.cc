#include "plan/evaluator.h"

#include <algorithm>
#include <cmath>

namespace hbmpc::plan {
namespace {

// Slope of one actuator's action at knot k (see plan.h); needs at least two knots.
double HermiteSlope(const Plan& plan, int k, int u) {
  const int last = plan.NumKnots() - 1;
  const int lo = std::max(k - 1, 0);
  const int hi = std::min(k + 1, last);
  return (plan.Action(hi)[u] - plan.Action(lo)[u]) / (plan.times[hi] - plan.times[lo]);
}

bool FitsModel(const Plan& plan, const mjModel* m) {
  if (plan.nu != m->nu || plan.times.empty()) return false;
  if (plan.num_feedback_knots == 0) return true;
  return plan.nq == m->nq && plan.nv == m->nv && plan.na == m->na;
}

// Four partial sums: a single running sum is bound by add latency, and K·dx is most of the cost
// of a feedback evaluation (19 rows of 50 for the H1).
double Dot(const double* a, const double* b, int n) {
  double s0 = 0, s1 = 0, s2 = 0, s3 = 0;
  int j = 0;
  for (; j + 4 <= n; j += 4) {
    s0 += a[j] * b[j];
    s1 += a[j + 1] * b[j + 1];
    s2 += a[j + 2] * b[j + 2];
    s3 += a[j + 3] * b[j + 3];
  }
  for (; j < n; ++j) s0 += a[j] * b[j];
  return (s0 + s1) + (s2 + s3);
}

}  // namespace

PlanEvaluator::PlanEvaluator(const mjModel* m)
    : model_(m), qpos_ref_(m->nq), dx_(2 * m->nv + m->na) {
  for (int j = 0; j < m->njnt; ++j) {
    if (m->jnt_type[j] == mjJNT_FREE) quat_adr_.push_back(m->jnt_qposadr[j] + 3);
    if (m->jnt_type[j] == mjJNT_BALL) quat_adr_.push_back(m->jnt_qposadr[j]);
  }
}

bool PlanEvaluator::Evaluate(const Plan& plan, double t, const double* qpos, const double* qvel,
                             const double* act, double* ctrl) {
  if (!FitsModel(plan, model_)) return false;
  int i = 0;
  double s = 0;
  if (!Locate(plan, t, &i, &s)) return false;

  InterpolateActions(plan, i, s, ctrl);
  AddFeedback(plan, i, s, qpos, qvel, act, ctrl);

  for (int u = 0; u < model_->nu; ++u) {
    if (!model_->actuator_ctrllimited[u]) continue;
    const double lo = model_->actuator_ctrlrange[2 * u];
    const double hi = model_->actuator_ctrlrange[2 * u + 1];
    ctrl[u] = std::min(std::max(ctrl[u], lo), hi);
  }
  return true;
}

bool PlanEvaluator::Locate(const Plan& plan, double t, int* i, double* s) {
  const std::vector<double>& times = plan.times;
  const int last = plan.NumKnots() - 1;
  // Written so that NaN fails it too.
  if (!(t <= times[last])) return false;
  if (t <= times[0] || t == times[last]) {
    *i = t <= times[0] ? 0 : last;
    *s = 0;
    return true;
  }
  // Consecutive calls (physics steps, rollout steps) mostly stay in an interval or move to the
  // next.
  auto in_interval = [&](int k) { return k < last && times[k] <= t && t < times[k + 1]; };
  if (in_interval(hint_)) {
    *i = hint_;
  } else if (in_interval(hint_ + 1)) {
    *i = ++hint_;
  } else {
    // times[0] < t < times[last], so the first knot after t exists and is not knot 0.
    const auto after = std::upper_bound(times.begin(), times.end(), t);
    hint_ = static_cast<int>(after - times.begin()) - 1;
    *i = hint_;
  }
  *s = (t - times[*i]) / (times[*i + 1] - times[*i]);
  return true;
}

void PlanEvaluator::InterpolateActions(const Plan& plan, int i, double s, double* ctrl) const {
  const int nu = plan.nu;
  const double* y0 = plan.Action(i);
  if (s == 0 || plan.interpolation == Interpolation::kZero) {
    std::copy(y0, y0 + nu, ctrl);
    return;
  }
  const double* y1 = plan.Action(i + 1);
  if (plan.interpolation == Interpolation::kLinear) {
    for (int u = 0; u < nu; ++u) ctrl[u] = y0[u] + s * (y1[u] - y0[u]);
    return;
  }
  const double h = plan.times[i + 1] - plan.times[i];
  const double s2 = s * s;
  const double s3 = s2 * s;
  const double h00 = 2 * s3 - 3 * s2 + 1;
  const double h10 = s3 - 2 * s2 + s;
  const double h01 = -2 * s3 + 3 * s2;
  const double h11 = s3 - s2;
  for (int u = 0; u < nu; ++u) {
    ctrl[u] = h00 * y0[u] + h10 * h * HermiteSlope(plan, i, u) + h01 * y1[u] +
              h11 * h * HermiteSlope(plan, i + 1, u);
  }
}

void PlanEvaluator::AddFeedback(const Plan& plan, int i, double s, const double* qpos,
                                const double* qvel, const double* act, double* ctrl) {
  const int f = plan.num_feedback_knots;
  if (f == 0) return;
  const bool inside = i < f - 1 || (i == f - 1 && (s == 0 || f == 1));
  if (!inside) return;
  // w: weight of feedback knot i + 1; zero when holding knot i (at a knot, or F == 1).
  const double w = i < f - 1 ? s : 0;
  const int nq = plan.nq, nv = plan.nv, na = plan.na, ndx = plan.Ndx();

  const double* qpos_ref = plan.QposRef(i);
  if (w != 0) {
    const double* q0 = plan.QposRef(i);
    const double* q1 = plan.QposRef(i + 1);
    for (int k = 0; k < nq; ++k) qpos_ref_[k] = q0[k] + w * (q1[k] - q0[k]);
    for (int adr : quat_adr_) {
      // q and −q are the same rotation; blend towards the nearer one so the path does not pass
      // through a near-zero quaternion.
      if (Dot(q0 + adr, q1 + adr, 4) < 0) {
        for (int k = 0; k < 4; ++k)
          qpos_ref_[adr + k] = q0[adr + k] - w * (q1[adr + k] + q0[adr + k]);
      }
      mju_normalize4(qpos_ref_.data() + adr);
    }
    qpos_ref = qpos_ref_.data();
  }
  mj_differentiatePos(model_, dx_.data(), 1, qpos_ref, qpos);

  const double* v0 = plan.QvelRef(i);
  const double* v1 = plan.QvelRef(w != 0 ? i + 1 : i);
  for (int k = 0; k < nv; ++k) dx_[nv + k] = qvel[k] - (v0[k] + w * (v1[k] - v0[k]));
  const double* a0 = plan.ActRef(i);
  const double* a1 = plan.ActRef(w != 0 ? i + 1 : i);
  for (int k = 0; k < na; ++k) dx_[2 * nv + k] = act[k] - (a0[k] + w * (a1[k] - a0[k]));

  // (1−w)·K_i·dx + w·K_{i+1}·dx equals the interpolated K(t)·dx without forming K(t). Past the
  // last gain knot its gain is held.
  const int g = plan.NumGainKnots();
  const int gain_knot = std::min(i, g - 1);
  const double wg = i + 1 < g ? w : 0;
  const double* k0 = plan.Gains(gain_knot);
  for (int u = 0; u < plan.nu; ++u) {
    double feedback = Dot(k0 + u * ndx, dx_.data(), ndx);
    if (wg != 0) {
      const double* k1 = plan.Gains(gain_knot + 1);
      feedback += wg * (Dot(k1 + u * ndx, dx_.data(), ndx) - feedback);
    }
    ctrl[u] += feedback;
  }
}

}  // namespace hbmpc::plan
