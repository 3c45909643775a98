#include "mpc_server/degradation.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace hbmpc::mpc_server {

DegradationPolicy::DegradationPolicy(DegradationSettings settings)
    : settings_(std::move(settings)), plans_per_level_(settings_.levels.size(), 0) {
  const DegradationSettings& s = settings_;
  auto fail = [](const std::string& what) { throw std::invalid_argument("degradation: " + what); };
  if (!(s.budget_ms > 0) || !std::isfinite(s.budget_ms)) fail("budget_ms must be > 0");
  if (s.patience < 1) fail("patience must be >= 1");
  if (s.recover_patience < 1) fail("recover_patience must be >= 1");
  if (!(s.headroom > 0 && s.headroom <= 1)) fail("headroom must be in (0, 1]");
  if (s.levels.empty() || s.levels[0] != 1.0) fail("levels must start at effort 1");
  for (size_t i = 1; i < s.levels.size(); ++i) {
    if (!(s.levels[i] > 0 && s.levels[i] < s.levels[i - 1])) {
      fail("levels must decrease and stay > 0");
    }
  }
}

void DegradationPolicy::PlanStarted(double now_s) {
  started_s_ = now_s;
  started_ = true;
}

bool DegradationPolicy::PlanPublished(double now_s, double scalable_ms) {
  if (!started_) return false;
  started_ = false;
  last_plan_ms_ = 1e3 * (now_s - started_s_);
  ++plans_per_level_[level_];
  const int last = static_cast<int>(settings_.levels.size()) - 1;
  if (last_plan_ms_ > settings_.budget_ms) {
    room_ = 0;
    if (++over_ >= settings_.patience && level_ < last) {
      ++level_;
      ++steps_down_;
      over_ = 0;
      return true;
    }
    return false;
  }
  over_ = 0;
  if (level_ == 0) return false;
  const double scalable = scalable_ms < 0 ? last_plan_ms_ : std::min(scalable_ms, last_plan_ms_);
  const double scaled =
      last_plan_ms_ + scalable * (settings_.levels[level_ - 1] / settings_.levels[level_] - 1);
  if (scaled >= settings_.headroom * settings_.budget_ms) {
    room_ = 0;
    return false;
  }
  if (++room_ >= settings_.recover_patience) {
    --level_;
    ++steps_up_;
    room_ = 0;
    return true;
  }
  return false;
}

}  // namespace hbmpc::mpc_server
