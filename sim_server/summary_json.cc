#include "sim_server/summary_json.h"

#include <algorithm>
#include <cmath>

namespace hbmpc::sim {
namespace {

double Percentile(std::vector<double> values, double p) {
  if (values.empty()) return 0;
  std::sort(values.begin(), values.end());
  const double rank = p / 100.0 * static_cast<double>(values.size() - 1);
  const size_t lo = static_cast<size_t>(std::floor(rank));
  const size_t hi = std::min(lo + 1, values.size() - 1);
  return values[lo] + (rank - static_cast<double>(lo)) * (values[hi] - values[lo]);
}

}  // namespace

nlohmann::json SummaryToJson(const ServerSummary& s) {
  return {
      {"physics_steps", s.physics_steps},
      {"sim_seconds", s.sim_seconds},
      {"wall_seconds", s.wall_seconds},
      {"realtime_factor", s.realtime_factor},
      {"steps_per_second", s.steps_per_second},
      {"lockstep_wait_seconds", s.lockstep_wait_seconds},
      {"plan_steps", s.plan_steps},
      {"fallback_steps", s.fallback_steps},
      {"plans_applied", s.plan_latencies_ms.size()},
      {"plan_latency_ms_median", Percentile(s.plan_latencies_ms, 50)},
      {"plan_latency_ms_p95", Percentile(s.plan_latencies_ms, 95)},
      {"plan_latency_ms_p99", Percentile(s.plan_latencies_ms, 99)},
      {"stale_plan_steps", s.stale_plan_steps},
      {"stale_plan_fraction", s.plan_steps > 0 ? static_cast<double>(s.stale_plan_steps) /
                                                     static_cast<double>(s.plan_steps)
                                               : 0.0},
      {"plan_age_ms_mean",
       s.plan_steps > 0 ? 1e3 * s.plan_age_sum_s / static_cast<double>(s.plan_steps) : 0.0},
      {"plan_age_ms_max", 1e3 * s.plan_age_max_s},
      {"diverged", s.diverged},
      {"divergence_reason", s.divergence_reason},
  };
}

}  // namespace hbmpc::sim
