#include "task_manager/summary_json.h"

#include <algorithm>
#include <cmath>

namespace hbmpc::task_manager {
namespace {

double Percentile(std::vector<double> v, double p) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  const double rank = p / 100.0 * static_cast<double>(v.size() - 1);
  const size_t lo = static_cast<size_t>(std::floor(rank));
  const size_t hi = std::min(lo + 1, v.size() - 1);
  return v[lo] + (rank - static_cast<double>(lo)) * (v[hi] - v[lo]);
}

// The median of the first or the last tenth of the plans (0 for fewer than 20): a long run's
// planner timing drift.
double TenthMedian(const std::vector<double>& v, bool last) {
  if (v.size() < 20) return 0;
  const size_t tenth = v.size() / 10;
  return last ? Percentile({v.end() - static_cast<std::ptrdiff_t>(tenth), v.end()}, 50)
              : Percentile({v.begin(), v.begin() + static_cast<std::ptrdiff_t>(tenth)}, 50);
}

}  // namespace

nlohmann::json SummaryToJson(const TaskManagerConfig& config, const Episode& episode,
                             const TaskManagerReport& report, const std::string& git_commit) {
  const EpisodeConfig& e = config.episode;
  nlohmann::json messages = report.messages;
  std::vector<double> falls;
  if (episode.fell()) falls.push_back(episode.fall_time());
  return {
      {"task", rewards::TaskKindName(e.task)},
      {"protocol", ProtocolName(e.protocol.kind)},
      {"cost", config.cost},
      {"planner", report.planner},
      {"reward_variant", rewards::RewardVariantName(e.reward_variant)},
      {"seed", e.seed},
      {"clock", config.clock},
      {"episode_id", config.episode_id},
      {"physics_steps_per_reward", e.protocol.physics_steps_per_reward},
      {"episode_steps", e.protocol.num_rewards},
      {"env_steps", episode.env_step()},
      {"score", episode.score()},
      {"score_per_1000", episode.score_per_1000()},
      {"rewards", episode.rewards()},
      {"terminated_by", EndedByName(episode.ended_by())},
      {"reason", episode.reason()},
      {"fell", episode.fell()},
      {"fall_time", episode.fall_time()},
      {"min_pelvis_height", episode.env_step() > 0 ? episode.min_pelvis_height() : 0.0},
      {"success", episode.success()},
      {"targets_reached", episode.targets_reached()},
      {"targets_per_minute",
       episode.env_step() > 0 ? 60.0 * episode.targets_reached() /
                                    (static_cast<double>(episode.env_step()) *
                                     e.protocol.physics_steps_per_reward * config.physics_timestep)
                              : 0.0},
      {"smoothness", episode.smoothness()},
      {"wall_seconds", report.wall_seconds},
      {"sim_seconds", report.sim_seconds},
      {"realtime_factor", report.realtime_factor},
      {"planner_iterations", report.planner_iterations},
      {"planner_seconds", report.planner_seconds},
      {"planner_ms_median", Percentile(report.planner_ms, 50)},
      {"planner_ms_p95", Percentile(report.planner_ms, 95)},
      {"planner_ms_median_first_tenth", TenthMedian(report.planner_ms, false)},
      {"planner_ms_median_last_tenth", TenthMedian(report.planner_ms, true)},
      {"messages", messages},
      {"state_gaps", report.state_gaps},
      {"reward_steps_missed", episode.reward_steps_missed()},
      {"disturbances", TotalsToJson(TallyDisturbances(report.disturbances, falls))},
      {"git_commit", git_commit},
  };
}

}  // namespace hbmpc::task_manager
