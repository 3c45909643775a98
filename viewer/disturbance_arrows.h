#pragma once
// Arrows for the sim's disturbances (disturbance_t, disturbances/README.md) at a moment: a push is
// drawn while it acts, a velocity kick for a moment after it. Pure geometry (no OpenGL), so that
// the live viewer and the log renderer draw the same arrows and a unit test can check them.

#include <mujoco/mujoco.h>

#include <array>
#include <vector>

#include "hbmpc_msgs/disturbance_t.hpp"

namespace hbmpc::viewer {

// A straight arrow in world coordinates (m), head at `to`.
struct Arrow {
  std::array<double, 3> from = {0, 0, 0};
  std::array<double, 3> to = {0, 0, 0};
  std::array<float, 4> rgba = {0.9f, 0.1f, 0.1f, 1.0f};
};

// A push of 150 N is drawn 1.5 m long.
inline constexpr double kArrowMetersPerNewton = 0.01;
// A kick of 1 m/s is drawn 0.5 m long, for kKickArrowSeconds of sim time after it.
inline constexpr double kArrowMetersPerMeterPerSecond = 0.5;
inline constexpr double kKickArrowSeconds = 0.25;

// The arrows of the disturbances acting at sim time t (a push over [start_time, start_time +
// duration), a kick over [start_time, start_time + kKickArrowSeconds)), each ending at its body's
// centre of mass (d->xipos: mj_kinematics must have run) and pointing along the force (red) or
// delta_v (orange), so that its tail shows where the push comes from. A disturbance naming a body
// the model does not have, or with no force or delta_v, draws nothing.
std::vector<Arrow> DisturbanceArrows(const mjModel* m, const mjData* d,
                                     const std::vector<hbmpc_msgs::disturbance_t>& disturbances,
                                     double t);

}  // namespace hbmpc::viewer
