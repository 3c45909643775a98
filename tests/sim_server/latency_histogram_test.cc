#include "sim_server/latency_histogram.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

namespace hbmpc::sim_server {
namespace {

double ExactPercentile(std::vector<double> v, double p) {
  std::sort(v.begin(), v.end());
  const double rank = p / 100.0 * static_cast<double>(v.size() - 1);
  const size_t lo = static_cast<size_t>(std::floor(rank));
  const size_t hi = std::min(lo + 1, v.size() - 1);
  return v[lo] + (rank - static_cast<double>(lo)) * (v[hi] - v[lo]);
}

TEST(LatencyHistogram, EmptyIsZero) { EXPECT_EQ(LatencyHistogram().Percentile(50), 0); }

TEST(LatencyHistogram, OneSampleIsItself) {
  LatencyHistogram h;
  h.Add(12.34);
  EXPECT_DOUBLE_EQ(h.Percentile(0), 12.34);
  EXPECT_DOUBLE_EQ(h.Percentile(50), 12.34);
  EXPECT_DOUBLE_EQ(h.Percentile(99), 12.34);
}

TEST(LatencyHistogram, PercentilesAreWithinABinOfTheExactOnes) {
  std::mt19937 rng(3);
  std::lognormal_distribution<double> latency(std::log(20.0), 0.3);
  LatencyHistogram h;
  std::vector<double> all;
  for (int i = 0; i < 50000; ++i) {
    const double ms = latency(rng);
    h.Add(ms);
    all.push_back(ms);
  }
  EXPECT_EQ(h.count(), 50000);
  for (const double p : {1.0, 50.0, 95.0, 99.0, 100.0}) {
    EXPECT_NEAR(h.Percentile(p), ExactPercentile(all, p), LatencyHistogram::kBinMs) << p;
  }
}

TEST(LatencyHistogram, BeyondTheRangeCountsAndReportsTheLargest) {
  LatencyHistogram h;
  h.Add(5.0);
  h.Add(4000.0);
  h.Add(9000.0);
  EXPECT_EQ(h.count(), 3);
  EXPECT_DOUBLE_EQ(h.Percentile(100), 9000.0);
  EXPECT_NEAR(h.Percentile(0), 5.0, LatencyHistogram::kBinMs);
}

}  // namespace
}  // namespace hbmpc::sim_server
