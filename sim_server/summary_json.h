#pragma once

#include <nlohmann/json.hpp>

#include "sim_server/server.h"

namespace hbmpc::sim_server {

// The summary sim_server prints at exit. Latencies are reduced to median / p95 / max (ms).
nlohmann::json SummaryToJson(const ServerSummary& summary);

}  // namespace hbmpc::sim_server
