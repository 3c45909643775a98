#pragma once
// Which feet stand on the floor, without contact sensors. Two detectors:
// - load (the default): the share of the robot's weight the servo torques put on the foot
//   (leg_load.h) — on above `load_on`, off below `load_off` — and the sole near the floor
//   (below `load_max_height`, so a leg pushing on nothing in a fall is not a stance);
// - kinematic: the estimate's height of the foot's lowest sole corner — touching down below `on`,
//   lifting off above `off`; the lower foot counts as standing up to `lowest_slack`.
// Both with hysteresis, so that noise does not flicker them. Measured on a recorded MPC Walk
// (tools/estimator_probe.cc, state_estimator/README.md): the kinematic one takes a swing foot
// that skims the floor for a stance foot, which drags the base velocity towards the swing foot's.

#include <array>

namespace hbmpc::state_estimator {

struct ContactConfig {
  enum class Detector { kLoad, kKinematic, kStill };
  Detector detector = Detector::kStill;
  // kStill: the sole near the floor (below `still_max_height`) and the foot nearly still (its
  // estimated world speed below `still_on`, lifting off above `still_off`); with neither foot so,
  // the slower of those near the floor stands.
  double still_max_height = 0.02;  // m
  double still_on = 0.2;           // m/s
  double still_off = 0.4;          // m/s
  double load_on = 0.2;            // fraction of the robot's weight
  double load_off = 0.1;           // fraction of the robot's weight
  double load_max_height = 0.03;   // m
  double on = 0.008;               // m
  double off = 0.015;              // m
  double lowest_slack = 0.04;      // m
};

class ContactDetector {
 public:
  explicit ContactDetector(const ContactConfig& config = {}) : config_(config) {}
  void Reset() { contact_.fill(false); }
  // heights: each foot's lowest sole point above the floor (m); loads: the vertical ground force
  // on each foot as a fraction of the robot's weight; speeds: each foot's estimated world speed
  // (m/s). Returns the feet in contact.
  const std::array<bool, 2>& Update(const std::array<double, 2>& heights,
                                    const std::array<double, 2>& loads,
                                    const std::array<double, 2>& speeds);
  const std::array<bool, 2>& contact() const { return contact_; }

 private:
  ContactConfig config_;
  std::array<bool, 2> contact_{false, false};
};

}  // namespace hbmpc::state_estimator
