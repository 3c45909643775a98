#pragma once
// The shaped residual pieces the H1 tasks share (mpc-port.md, "Shaped residuals"). Each reads
// only sensor values; the callers pick which ones a task uses and in which order.

#include "costs/h1_sensors.h"

namespace hbmpc::costs {

// h / sqrt(h² + 0.45²) − 0.4: about 0.54 upright, negative once the torso COM is below ~0.2 m,
// so that terms scaled by it fade out (or reverse) when the robot has fallen.
double Standing(double torso_com_height);

// Capture-point balance (2): the xy offset of cp = torso COM + 0.3·its velocity from its
// projection onto the segment between the feet (shortened by 5 cm at each end), times standing.
void BalanceResidual(const H1Readings& s, double standing, double out[2]);

// Upright (8): [torso z_z − 1, 0.3·(pelvis z_z − 1), 0.1·standing·(right foot z − ẑ),
// 0.1·standing·(left foot z − ẑ)].
void UprightResidual(const H1Readings& s, double standing, double out[8]);

// ½(pelvis subtree + torso subtree linear velocity), xy.
void ComVelocityXy(const H1Readings& s, double out[2]);

// Move feet (2): (com_vel − ½ right foot vel − ½ left foot vel)_xy · standing.
void MoveFeetResidual(const H1Readings& s, const double com_velocity_xy[2], double standing,
                      double out[2]);

// Friction (2), per foot (left, right): how far the foot's force leaves the cone a floor of
// coefficient `ratio` allows, max(0, |F_h| − ratio·|F_v| − deadband) / weight, where F is the
// foot force sensor's reading, F_v its part along world z and F_h the rest (|F_h| smoothed by
// 1 N near 0), `deadband` (N) absorbs the foot's own weight and inertia, and `weight` (N) makes
// the residual a share of the robot's weight.
void FrictionResidual(const H1Readings& s, double ratio, double deadband, double weight,
                      double out[2]);

// Normalised xy of the summed x axes of torso, pelvis and both feet (the heading). Falls back to
// (1, 0) if the sum has no horizontal part (all four axes vertical), which leaves the face-forward
// residual bounded instead of NaN.
void HeadingXy(const H1Readings& s, double out[2]);

// Mean z of the two foot sites.
double MeanFeetHeight(const H1Readings& s);

}  // namespace hbmpc::costs
