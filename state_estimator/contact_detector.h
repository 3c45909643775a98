#pragma once
// Which feet stand on the floor, without contact sensors: from kinematics, as the estimate places
// each foot's lowest sole corner above the floor. A foot touches down below `on` and lifts off
// above `off` (hysteresis, so the estimate's noise does not flicker it); the lower foot counts as
// standing up to `lowest_slack` (a walking humanoid always has a foot down, and a drifting height
// estimate must not leave it with none).

#include <array>

namespace hbmpc::state_estimator {

struct ContactConfig {
  double on = 0.008;           // m
  double off = 0.015;          // m
  double lowest_slack = 0.04;  // m
};

class ContactDetector {
 public:
  explicit ContactDetector(const ContactConfig& config = {}) : config_(config) {}
  void Reset() { contact_.fill(false); }
  // heights: each foot's lowest sole point above the floor (m). Returns the feet in contact.
  const std::array<bool, 2>& Update(const std::array<double, 2>& heights);
  const std::array<bool, 2>& contact() const { return contact_; }

 private:
  ContactConfig config_;
  std::array<bool, 2> contact_{false, false};
};

}  // namespace hbmpc::state_estimator
