#include "costs/shaping.h"

#include <algorithm>
#include <cmath>

namespace hbmpc::costs {
namespace {

constexpr double kStandingScale = 0.45;
constexpr double kStandingOffset = 0.4;
// The capture point looks this far ahead along the torso COM velocity (s).
constexpr double kCaptureTime = 0.3;
// Both the capture point and the feet are flattened to this height before projecting.
constexpr double kFlatHeight = 1e-3;
// The support segment ends this far inside each foot site.
constexpr double kFootMargin = 0.05;

}  // namespace

double Standing(double torso_com_height) {
  const double h = torso_com_height;
  return h / std::sqrt(h * h + kStandingScale * kStandingScale) - kStandingOffset;
}

void BalanceResidual(const H1Readings& s, double standing, double out[2]) {
  const double cp[3] = {s.torso_subtreecom[0] + kCaptureTime * s.torso_subtreelinvel[0],
                        s.torso_subtreecom[1] + kCaptureTime * s.torso_subtreelinvel[1],
                        kFlatHeight};
  const double* right = s.right_foot_pos;
  const double* left = s.left_foot_pos;
  // With both z set to the same height, the axis and the centre are horizontal.
  double axis[2] = {right[0] - left[0], right[1] - left[1]};
  const double distance = std::sqrt(axis[0] * axis[0] + axis[1] * axis[1]);
  if (distance > 0.0) {
    axis[0] /= distance;
    axis[1] /= distance;
  }
  // Feet closer than twice the margin leave a segment of length 0 (the centre), not a negative
  // half-length, for which the clamp below would be undefined.
  const double half_length = std::max(0.5 * distance - kFootMargin, 0.0);
  const double centre[2] = {0.5 * (right[0] + left[0]), 0.5 * (right[1] + left[1])};
  const double along = (cp[0] - centre[0]) * axis[0] + (cp[1] - centre[1]) * axis[1];
  const double clamped = std::clamp(along, -half_length, half_length);
  const double projected[2] = {centre[0] + clamped * axis[0], centre[1] + clamped * axis[1]};
  out[0] = (cp[0] - projected[0]) * standing;
  out[1] = (cp[1] - projected[1]) * standing;
}

void UprightResidual(const H1Readings& s, double standing, double out[8]) {
  out[0] = s.torso_zaxis[2] - 1.0;
  out[1] = 0.3 * (s.pelvis_zaxis[2] - 1.0);
  const double foot_scale = 0.1 * standing;
  for (int i = 0; i < 3; ++i) {
    const double up = i == 2 ? 1.0 : 0.0;
    out[2 + i] = foot_scale * (s.right_foot_zaxis[i] - up);
    out[5 + i] = foot_scale * (s.left_foot_zaxis[i] - up);
  }
}

void ComVelocityXy(const H1Readings& s, double out[2]) {
  for (int i = 0; i < 2; ++i) {
    out[i] = 0.5 * (s.pelvis_subtreelinvel[i] + s.torso_subtreelinvel[i]);
  }
}

void MoveFeetResidual(const H1Readings& s, const double com_velocity_xy[2], double standing,
                      double out[2]) {
  for (int i = 0; i < 2; ++i) {
    out[i] = (com_velocity_xy[i] - 0.5 * s.right_foot_linvel[i] - 0.5 * s.left_foot_linvel[i]) *
             standing;
  }
}

namespace {

double FootFrictionExcess(const double* force, const double* x_axis, const double* z_axis,
                          double ratio, double deadband) {
  // World z in the site frame is the third row of the site's rotation: the z components of its
  // x, y (= z × x) and z axes.
  const double y_axis_z = z_axis[0] * x_axis[1] - z_axis[1] * x_axis[0];
  const double up[3] = {x_axis[2], y_axis_z, z_axis[2]};
  const double vertical = force[0] * up[0] + force[1] * up[1] + force[2] * up[2];
  double horizontal2 = 0.0;
  for (int i = 0; i < 3; ++i) {
    const double h = force[i] - vertical * up[i];
    horizontal2 += h * h;
  }
  constexpr double kSmoothing = 1.0;  // N
  const double horizontal = std::sqrt(horizontal2 + kSmoothing * kSmoothing) - kSmoothing;
  return std::max(0.0, horizontal - ratio * std::abs(vertical) - deadband);
}

}  // namespace

void FrictionResidual(const H1Readings& s, double ratio, double deadband, double weight,
                      double out[2]) {
  out[0] =
      FootFrictionExcess(s.left_foot_force, s.left_foot_xaxis, s.left_foot_zaxis, ratio, deadband) /
      weight;
  out[1] = FootFrictionExcess(s.right_foot_force, s.right_foot_xaxis, s.right_foot_zaxis, ratio,
                              deadband) /
           weight;
}

void HeadingXy(const H1Readings& s, double out[2]) {
  double sum[2];
  for (int i = 0; i < 2; ++i) {
    sum[i] = s.torso_xaxis[i] + s.pelvis_xaxis[i] + s.left_foot_xaxis[i] + s.right_foot_xaxis[i];
  }
  const double norm = std::sqrt(sum[0] * sum[0] + sum[1] * sum[1]);
  if (norm > 0.0) {
    out[0] = sum[0] / norm;
    out[1] = sum[1] / norm;
  } else {
    out[0] = 1.0;
    out[1] = 0.0;
  }
}

double MeanFeetHeight(const H1Readings& s) {
  return 0.5 * (s.left_foot_pos[2] + s.right_foot_pos[2]);
}

}  // namespace hbmpc::costs
