#include "task_manager/walk_schedule.h"

#include <charconv>
#include <cmath>
#include <numbers>
#include <stdexcept>

namespace hbmpc::task_manager {
namespace {

constexpr double kDegreesPerRadian = 180.0 / std::numbers::pi;

double ParseNumber(const std::string& text, const std::string& entry, const char* what) {
  size_t used = 0;
  double value = 0;
  try {
    value = std::stod(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used == 0 || used != text.size()) {
    throw std::invalid_argument("walk schedule entry '" + entry + "': " + what + " '" + text +
                                "' is not a number (expected TIME:SPEED:DIRECTION, e.g. 8:0.6:30)");
  }
  return value;
}

// Shortest round-trip text of a double, so that Format ∘ Parse gives back the same numbers.
std::string Exact(double value) {
  char buffer[32];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, value);
  return std::string(buffer, result.ptr);
}

}  // namespace

// The same expression as the Walk cost uses for its goal.direction.
double WalkGoal::direction_rad() const { return direction_deg * std::numbers::pi / 180.0; }

void ValidateWalkSchedule(const std::vector<WalkGoal>& schedule) {
  if (schedule.empty()) throw std::invalid_argument("walk schedule: needs at least one entry");
  for (size_t i = 0; i < schedule.size(); ++i) {
    const WalkGoal& g = schedule[i];
    const std::string where = "walk schedule entry " + std::to_string(i) + ": ";
    if (!std::isfinite(g.from_time)) throw std::invalid_argument(where + "time must be finite");
    if (i == 0 && g.from_time != 0.0) {
      throw std::invalid_argument(where + "the first entry must start at time 0 (got " +
                                  std::to_string(g.from_time) + ")");
    }
    if (i > 0 && !(g.from_time > schedule[i - 1].from_time)) {
      throw std::invalid_argument(where + "times must increase strictly (" +
                                  std::to_string(g.from_time) + " after " +
                                  std::to_string(schedule[i - 1].from_time) + ")");
    }
    if (!(g.speed > 0.0 && g.speed <= 10.0)) {
      throw std::invalid_argument(where + "speed must lie in (0, 10] m/s (got " +
                                  std::to_string(g.speed) + ")");
    }
    if (!std::isfinite(g.direction_deg))
      throw std::invalid_argument(where + "direction must be finite");
  }
}

int WalkGoalIndexAt(const std::vector<WalkGoal>& schedule, double time) {
  int index = 0;
  while (index + 1 < static_cast<int>(schedule.size()) && schedule[index + 1].from_time <= time) {
    ++index;
  }
  return index;
}

std::vector<WalkGoal> ParseWalkSchedule(const std::string& text) {
  std::vector<WalkGoal> schedule;
  for (size_t start = 0; start <= text.size();) {
    const size_t comma = std::min(text.find(',', start), text.size());
    const std::string entry = text.substr(start, comma - start);
    const size_t a = entry.find(':');
    const size_t b = a == std::string::npos ? a : entry.find(':', a + 1);
    if (b == std::string::npos || entry.find(':', b + 1) != std::string::npos) {
      throw std::invalid_argument(
          "walk schedule entry '" + entry +
          "': expected TIME:SPEED:DIRECTION (s, m/s, degrees), e.g. 8:0.6:30");
    }
    WalkGoal g;
    g.from_time = ParseNumber(entry.substr(0, a), entry, "time");
    g.speed = ParseNumber(entry.substr(a + 1, b - a - 1), entry, "speed");
    g.direction_deg = ParseNumber(entry.substr(b + 1), entry, "direction");
    schedule.push_back(g);
    start = comma + 1;
  }
  ValidateWalkSchedule(schedule);
  return schedule;
}

std::string FormatWalkSchedule(const std::vector<WalkGoal>& schedule) {
  std::string out;
  for (const WalkGoal& g : schedule) {
    if (!out.empty()) out += ",";
    out += Exact(g.from_time) + ":" + Exact(g.speed) + ":" + Exact(g.direction_deg);
  }
  return out;
}

}  // namespace hbmpc::task_manager
