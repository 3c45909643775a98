#include "sim_server/summary_json.h"

#include "disturbances/spec_json.h"
#include "plant/plant.h"
#include "sensors/noise.h"

namespace hbmpc::sim_server {
nlohmann::json SummaryToJson(const ServerSummary& s) {
  nlohmann::json j = {
      {"physics_steps", s.physics_steps},
      {"sim_seconds", s.sim_seconds},
      {"wall_seconds", s.wall_seconds},
      {"realtime_factor", s.realtime_factor},
      {"steps_per_second", s.steps_per_second},
      {"lockstep_wait_seconds", s.lockstep_wait_seconds},
      {"plan_steps", s.plan_steps},
      {"fallback_steps", s.fallback_steps},
      {"plans_applied", s.plan_latencies_ms.count()},
      {"plan_latency_ms_median", s.plan_latencies_ms.Percentile(50)},
      {"plan_latency_ms_p95", s.plan_latencies_ms.Percentile(95)},
      {"plan_latency_ms_p99", s.plan_latencies_ms.Percentile(99)},
      {"stale_plan_steps", s.stale_plan_steps},
      {"stale_plan_fraction", s.plan_steps > 0 ? static_cast<double>(s.stale_plan_steps) /
                                                     static_cast<double>(s.plan_steps)
                                               : 0.0},
      {"plan_age_ms_mean",
       s.plan_steps > 0 ? 1e3 * s.plan_age_sum_s / static_cast<double>(s.plan_steps) : 0.0},
      {"plan_age_ms_max", 1e3 * s.plan_age_max_s},
      {"past_feedback_steps", s.past_feedback_steps},
      {"diverged", s.diverged},
      {"divergence_reason", s.divergence_reason},
  };
  if (s.has_plant) {
    // Before any reset the model is the shipped scene: no plant was drawn yet.
    j["plant"] = s.plant_drawn ? plant::Describe(s.plant) : nlohmann::json(nullptr);
    j["plant_episode_id"] = s.plant_episode_id;
    j["plant_seed"] = s.plant_seed;
    j["plant_randomization"] = plant::Describe(s.plant_randomization);
  }
  if (s.has_disturbances) {
    j["disturbances"] = disturbances::Describe(s.disturbance_spec);
    nlohmann::json applied = nlohmann::json::array();
    for (const auto& [episode_id, d] : s.disturbances_applied) {
      applied.push_back({
          {"episode_id", episode_id},
          {"physics_step", d.start_step},
          {"kind", d.kind == disturbances::Kind::kPush ? "push" : "kick"},
          {"source", d.source},
          {"source_index", d.source_index},
          {"body", d.body},
          {"start_time", d.start_time},
          {"duration", d.duration},
          {"force", d.force},
          {"delta_v", d.delta_v},
          {"impulse", d.impulse},
      });
    }
    j["disturbances_applied"] = applied;
    j["disturbances_applied_count"] = s.disturbances_applied_count;
  }
  if (s.has_sensors) {
    j["sensor_noise"] = sensors::Describe(s.sensor_noise);
    j["sensors_published"] = s.sensors_published;
    j["sensors_dropped"] = s.sensors_dropped;
    j["sensors_us_per_step"] =
        s.physics_steps > 0 ? 1e6 * s.sensors_seconds / static_cast<double>(s.physics_steps) : 0.0;
  }
  return j;
}

}  // namespace hbmpc::sim_server
