#include "task_manager/disturbance_tally.h"

#include <algorithm>

#include "hbmpc_msgs/disturbance_t.hpp"

namespace hbmpc::task_manager {

DisturbanceTotals TallyDisturbances(std::span<const DisturbanceRecord> disturbances,
                                    std::span<const double> fall_times) {
  DisturbanceTotals t;
  auto falls_after = [](double fall, const DisturbanceRecord& d) {
    return fall >= d.start_time && fall <= d.start_time + kFallWindowSeconds;
  };
  for (const DisturbanceRecord& d : disturbances) {
    ++t.applied;
    if (d.kind == hbmpc_msgs::disturbance_t::PUSH) ++t.pushes;
    if (d.kind == hbmpc_msgs::disturbance_t::KICK) ++t.kicks;
    t.largest_impulse = std::max(t.largest_impulse, d.impulse);
    const bool survived = std::none_of(fall_times.begin(), fall_times.end(), [&](double fall) {
      return fall < d.start_time || falls_after(fall, d);
    });
    if (survived) t.largest_impulse_survived = std::max(t.largest_impulse_survived, d.impulse);
  }
  for (const double fall : fall_times) {
    if (std::any_of(disturbances.begin(), disturbances.end(),
                    [&](const DisturbanceRecord& d) { return falls_after(fall, d); })) {
      ++t.falls_within_3s;
    }
  }
  return t;
}

nlohmann::json TotalsToJson(const DisturbanceTotals& t) {
  return {
      {"applied", t.applied},
      {"pushes", t.pushes},
      {"kicks", t.kicks},
      {"largest_impulse", t.largest_impulse},
      {"falls_within_3s", t.falls_within_3s},
      {"largest_impulse_survived", t.largest_impulse_survived},
  };
}

}  // namespace hbmpc::task_manager
