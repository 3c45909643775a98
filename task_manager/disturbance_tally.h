#pragma once
// summary.json's "disturbances": what the sim's disturbance_t messages of an episode add up to
// against the episode's falls. Apart from the loop so that the task manager online and the
// logger's report from a log count the same, and so that it is tested on hand-worked times.

#include <cstdint>
#include <nlohmann/json.hpp>
#include <span>
#include <string>
#include <vector>

namespace hbmpc::task_manager {

// What the tally needs of one disturbance_t (checked by the receiver: disturbances::CheckMessage).
struct DisturbanceRecord {
  int8_t kind = 0;  // disturbance_t::PUSH or KICK
  std::string source;
  int32_t source_index = 0;
  double start_time = 0;  // s of sim time
  double impulse = 0;     // N s
};

// A fall "within 3 s after" a disturbance is one whose time is in [start_time, start_time + 3].
inline constexpr double kFallWindowSeconds = 3.0;

struct DisturbanceTotals {
  int64_t applied = 0;
  int64_t pushes = 0;
  int64_t kicks = 0;
  double largest_impulse = 0;  // N s, over all of them (0 when none)
  // Falls with at least one disturbance started in the 3 s before (or at) them. An episode records
  // its first fall only (Stand and Walk end there), so this is 0 or 1 per episode.
  int64_t falls_within_3s = 0;
  // The largest impulse of a disturbance with no fall within 3 s after its start and no fall
  // before it (one that hit a robot already down survived nothing); 0 when none. The window may
  // reach past the episode's end: a disturbance in its last 3 s counts as survived if the episode
  // ended without a fall.
  double largest_impulse_survived = 0;
};

// fall_times: the episode's falls (s of sim time; empty when it did not fall).
DisturbanceTotals TallyDisturbances(std::span<const DisturbanceRecord> disturbances,
                                    std::span<const double> fall_times);

// {"applied", "pushes", "kicks", "largest_impulse", "falls_within_3s",
//  "largest_impulse_survived"}
nlohmann::json TotalsToJson(const DisturbanceTotals& t);

}  // namespace hbmpc::task_manager
