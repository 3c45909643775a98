#pragma once
// The scenario a log was recorded under: run_metadata_t.config_yaml is the launcher's resolved
// scenario (scenario::ToYaml), read back with the launcher's own parser.

#include <optional>

#include "logger/decoded_log.h"
#include "scenario/scenario.h"

namespace hbmpc::logger {

// nullopt when the log has no metadata or no configuration; throws std::runtime_error when the
// configuration is not a valid scenario.
std::optional<scenario::Scenario> LoggedScenario(const DecodedLog& log);

}  // namespace hbmpc::logger
