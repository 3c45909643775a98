#include "viewer/disturbance_arrows.h"

namespace hbmpc::viewer {

std::vector<Arrow> DisturbanceArrows(const mjModel* m, const mjData* d,
                                     const std::vector<hbmpc_msgs::disturbance_t>& disturbances,
                                     double t) {
  // Sim times are multiples of the timestep: allow for their rounding.
  constexpr double kSlack = 1e-9;
  std::vector<Arrow> arrows;
  for (const hbmpc_msgs::disturbance_t& x : disturbances) {
    const bool push = x.kind == hbmpc_msgs::disturbance_t::PUSH;
    const double shown = push ? x.duration : kKickArrowSeconds;
    if (t < x.start_time - kSlack || t >= x.start_time + shown - kSlack) continue;
    const int body = mj_name2id(m, mjOBJ_BODY, x.body.c_str());
    if (body < 0) continue;
    const double* v = push ? x.force : x.delta_v;
    const double scale = push ? kArrowMetersPerNewton : kArrowMetersPerMeterPerSecond;
    if (v[0] == 0 && v[1] == 0 && v[2] == 0) continue;
    Arrow a;
    for (int k = 0; k < 3; ++k) {
      a.to[k] = d->xipos[3 * body + k];
      a.from[k] = a.to[k] - scale * v[k];
    }
    if (!push) a.rgba = {1.0f, 0.55f, 0.0f, 1.0f};
    arrows.push_back(a);
  }
  return arrows;
}

}  // namespace hbmpc::viewer
