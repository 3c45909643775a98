#include "state_estimator/contact_detector.h"

namespace hbmpc::state_estimator {

const std::array<bool, 2>& ContactDetector::Update(const std::array<double, 2>& heights) {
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
