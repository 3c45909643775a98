#include "mpc_server/ilqg/retime.h"

#include <algorithm>
#include <cmath>

namespace hbmpc::mpc_server::ilqg {
namespace {

void Blend(const double* a, const double* b, int n, double s, double* out) {
  for (int i = 0; i < n; ++i) out[i] = a[i] + s * (b[i] - a[i]);
}

// Normalised linear interpolation of unit quaternions along the shorter arc.
void BlendQuaternion(const double* a, const double* b, double s, double* out) {
  const double dot = a[0] * b[0] + a[1] * b[1] + a[2] * b[2] + a[3] * b[3];
  const double sign = dot < 0 ? -1.0 : 1.0;
  double norm = 0;
  for (int i = 0; i < 4; ++i) {
    out[i] = (1 - s) * a[i] + s * sign * b[i];
    norm += out[i] * out[i];
  }
  norm = std::sqrt(norm);
  if (norm > 0) {
    for (int i = 0; i < 4; ++i) out[i] /= norm;
  }
}

void BlendQpos(const mjModel* m, const double* a, const double* b, double s, double* out) {
  Blend(a, b, m->nq, s, out);
  for (int j = 0; j < m->njnt; ++j) {
    const int adr = m->jnt_qposadr[j];
    if (m->jnt_type[j] == mjJNT_FREE) {
      BlendQuaternion(a + adr + 3, b + adr + 3, s, out + adr + 3);
    } else if (m->jnt_type[j] == mjJNT_BALL) {
      BlendQuaternion(a + adr, b + adr, s, out + adr);
    }
  }
}

}  // namespace

void RetimePlan(const mjModel* m, const plan::Plan& in, const double* times, int num_times,
                plan::Plan* out) {
  const int nu = in.nu, nq = in.nq, nv = in.nv, na = in.na, ndx = in.Ndx();
  out->interpolation = in.interpolation;
  out->nu = nu;
  out->nq = nq;
  out->nv = nv;
  out->na = na;
  out->num_feedback_knots = num_times;
  out->times.assign(times, times + num_times);
  out->actions.resize(static_cast<std::size_t>(num_times) * nu);
  out->qpos_ref.resize(static_cast<std::size_t>(num_times) * nq);
  out->qvel_ref.resize(static_cast<std::size_t>(num_times) * nv);
  out->act_ref.resize(static_cast<std::size_t>(num_times) * na);
  out->gains.resize(static_cast<std::size_t>(num_times) * nu * ndx);

  const int n = in.NumKnots();
  int i = 0;  // old interval [t_i, t_{i+1}) containing the new time; times increase
  for (int k = 0; k < num_times; ++k) {
    const double t = times[k];
    while (i + 1 < n - 1 && t >= in.times[i + 1]) ++i;
    int a = i, b = std::min(i + 1, n - 1);
    double s = 0;
    if (t <= in.times.front()) {
      a = b = 0;
    } else if (t >= in.times.back()) {
      a = b = n - 1;
    } else {
      s = (t - in.times[a]) / (in.times[b] - in.times[a]);
    }
    Blend(in.Action(a), in.Action(b), nu, s, out->actions.data() + k * nu);
    BlendQpos(m, in.QposRef(a), in.QposRef(b), s, out->qpos_ref.data() + k * nq);
    Blend(in.QvelRef(a), in.QvelRef(b), nv, s, out->qvel_ref.data() + k * nv);
    Blend(in.ActRef(a), in.ActRef(b), na, s, out->act_ref.data() + k * na);
    Blend(in.Gains(a), in.Gains(b), nu * ndx, s, out->gains.data() + k * nu * ndx);
  }
}

}  // namespace hbmpc::mpc_server::ilqg
