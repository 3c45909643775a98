#include "sim_server/latency_histogram.h"

#include <algorithm>
#include <cmath>

namespace hbmpc::sim_server {

LatencyHistogram::LatencyHistogram()
    : bins_(static_cast<size_t>(std::lround(kRangeMs / kBinMs)), 0) {}

void LatencyHistogram::Add(double ms) {
  if (!std::isfinite(ms)) return;
  ms = std::max(ms, 0.0);
  const size_t bin = std::min(static_cast<size_t>(ms / kBinMs), bins_.size() - 1);
  ++bins_[bin];
  min_ = count_ == 0 ? ms : std::min(min_, ms);
  max_ = count_ == 0 ? ms : std::max(max_, ms);
  ++count_;
}

double LatencyHistogram::Percentile(double p) const {
  if (count_ == 0) return 0;
  // The rank as for sorted samples (position p·(n−1)), found in its bin and placed linearly
  // between the bin's edges by its position among the bin's samples.
  const double rank = p / 100.0 * static_cast<double>(count_ - 1);
  int64_t before = 0;
  for (size_t b = 0; b < bins_.size(); ++b) {
    if (bins_[b] == 0) continue;
    if (rank < static_cast<double>(before + bins_[b])) {
      if (b == bins_.size() - 1) return max_;  // beyond the range: only the largest is known
      const double lo = static_cast<double>(b) * kBinMs;
      const double within = (rank - static_cast<double>(before) + 0.5) / bins_[b];
      const double value = lo + within * kBinMs;
      return std::clamp(value, min_, max_);
    }
    before += bins_[b];
  }
  return max_;
}

}  // namespace hbmpc::sim_server
