#include "logger/logged_scenario.h"

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <stdexcept>

namespace hbmpc::logger {

std::optional<scenario::Scenario> LoggedScenario(const DecodedLog& log) {
  const hbmpc_msgs::run_metadata_t* metadata = log.metadata();
  if (metadata == nullptr || metadata->config_yaml.empty()) return std::nullopt;
  // LoadScenario reads files; a private temporary one keeps the launcher's parser the only one.
  const auto path = std::filesystem::temp_directory_path() /
                    ("hbmpc_logged_scenario_" + std::to_string(getpid()) + ".yaml");
  std::ofstream(path) << metadata->config_yaml;
  try {
    scenario::Scenario s = scenario::LoadScenario(path.string());
    std::filesystem::remove(path);
    return s;
  } catch (const std::exception& e) {
    std::filesystem::remove(path);
    throw std::runtime_error(std::string("the log's configuration is not a valid scenario: ") +
                             e.what());
  }
}

}  // namespace hbmpc::logger
