#include "mpc_server/sampling/candidate_noise.h"

#include <algorithm>

#include "random/rng.h"

namespace hbmpc::mpc_server::sampling {

void NoiseScales(const mjModel* m, double noise_std, bool absolute, double* scales) {
  for (int u = 0; u < m->nu; ++u) {
    const double* range = m->actuator_ctrlrange + 2 * u;
    const bool relative = !absolute && m->actuator_ctrllimited[u];
    scales[u] = relative ? noise_std * 0.5 * (range[1] - range[0]) : noise_std;
  }
}

void PerturbActions(const mjModel* m, const double* nominal, int num_knots, const double* scales,
                    uint64_t seed, double* out) {
  random::Rng rng(seed);
  const int nu = m->nu;
  for (int k = 0; k < num_knots; ++k) {
    for (int u = 0; u < nu; ++u) {
      out[k * nu + u] = nominal[k * nu + u] + scales[u] * rng.Normal();
    }
  }
  ClampActions(m, num_knots, out);
}

void ClampActions(const mjModel* m, int num_knots, double* actions) {
  const int nu = m->nu;
  for (int u = 0; u < nu; ++u) {
    if (!m->actuator_ctrllimited[u]) continue;
    const double lo = m->actuator_ctrlrange[2 * u];
    const double hi = m->actuator_ctrlrange[2 * u + 1];
    for (int k = 0; k < num_knots; ++k) {
      actions[k * nu + u] = std::clamp(actions[k * nu + u], lo, hi);
    }
  }
}

}  // namespace hbmpc::mpc_server::sampling
