#pragma once
// Plan latencies (ms) for the sim's summary, in bounded memory: a sim that runs for days applies
// millions of plans, and keeping each latency grew its memory by ~1.2 MB per half hour of
// realtime Walk (bench/soak.py). Bins of 0.05 ms up to 2 s; percentiles interpolate by rank inside
// a bin, so they are within one bin of the exact ones. Latencies above the range are counted in
// the last bin and reported as the largest seen.

#include <cstdint>
#include <vector>

namespace hbmpc::sim_server {

class LatencyHistogram {
 public:
  static constexpr double kBinMs = 0.05;
  static constexpr double kRangeMs = 2000.0;

  LatencyHistogram();

  void Add(double ms);
  int64_t count() const { return count_; }
  // The p-th percentile (0–100), 0 when empty.
  double Percentile(double p) const;

 private:
  std::vector<uint32_t> bins_;
  int64_t count_ = 0;
  double min_ = 0, max_ = 0;
};

}  // namespace hbmpc::sim_server
