#pragma once
// A flag whose value is JSON (sim_server --plant, --plant-randomization, --disturbances,
// mpc_server --planner-model): one reading, so that a malformed value names its flag alike in
// every process.

#include <nlohmann/json.hpp>
#include <string>

namespace hbmpc::bus {

// `text` parsed as JSON. Throws std::invalid_argument "<flag>: not valid JSON (<parser's
// reason>): <text>" when it is not.
nlohmann::json ParseJsonFlag(const std::string& flag, const std::string& text);

}  // namespace hbmpc::bus
