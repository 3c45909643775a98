#pragma once

#include <nlohmann/json.hpp>

#include "sim_server/server.h"

namespace hbmpc::sim_server {

// The summary sim_server prints at exit. Latencies are reduced to median / p95 / max (ms). With a
// plant (--plant, --plant-randomization) also: plant (every value of the last reset's plant,
// plant::Describe; null before any reset), plant_episode_id and plant_seed (the reset it was drawn
// for) and plant_randomization (the ranges).
nlohmann::json SummaryToJson(const ServerSummary& summary);

}  // namespace hbmpc::sim_server
