#include "state_estimator/contact_detector.h"

namespace hbmpc::state_estimator {

const std::array<bool, 2>& ContactDetector::Update(const std::array<double, 2>& heights,
                                                   const std::array<double, 2>& loads,
                                                   const std::array<double, 2>& speeds) {
  if (config_.detector == ContactConfig::Detector::kStill) {
    for (int f = 0; f < 2; ++f) {
      const bool still = contact_[f] ? speeds[f] < config_.still_off : speeds[f] < config_.still_on;
      contact_[f] = still && heights[f] < config_.still_max_height;
    }
    if (!contact_[0] && !contact_[1]) {
      const int slower = speeds[0] <= speeds[1] ? 0 : 1;
      if (heights[slower] < config_.still_max_height) contact_[slower] = true;
    }
    return contact_;
  }
  if (config_.detector == ContactConfig::Detector::kLoad) {
    for (int f = 0; f < 2; ++f) {
      const bool loaded = contact_[f] ? loads[f] > config_.load_off : loads[f] > config_.load_on;
      contact_[f] = loaded && heights[f] < config_.load_max_height;
    }
    return contact_;
  }
  for (int f = 0; f < 2; ++f) {
    contact_[f] = contact_[f] ? heights[f] < config_.off : heights[f] < config_.on;
  }
  const int lower = heights[0] <= heights[1] ? 0 : 1;
  if (!contact_[0] && !contact_[1] && heights[lower] < config_.lowest_slack) {
    contact_[lower] = true;
  }
  return contact_;
}

}  // namespace hbmpc::state_estimator
