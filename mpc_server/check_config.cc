#include "mpc_server/check_config.h"

#include <exception>
#include <memory>

#include "costs/task_cost.h"
#include "mpc_server/planner_factory.h"

namespace hbmpc::mpc_server {

std::string ConfigRefusal::Line() const {
  return "refused " + flag + (name.empty() ? "" : " " + name) + ": " + why;
}

std::optional<ConfigRefusal> CheckConfig(const mjModel* m, const ConfigToCheck& config) {
  std::unique_ptr<costs::Cost> cost;
  try {
    cost = costs::MakeTaskCost(m, config.task, config.cost);
  } catch (const std::exception& e) {
    return ConfigRefusal{"--cost", "", e.what()};
  }
  for (const auto& [name, value] : config.cost_parameters) {
    try {
      cost->SetParameter(name, value);
    } catch (const std::exception& e) {
      return ConfigRefusal{"--cost-param", name, e.what()};
    }
  }
  if (!config.check_planner) return std::nullopt;
  try {
    MakePlanner(config.planner, m, config.settings);
  } catch (const std::exception& e) {
    return ConfigRefusal{"--setting", "", e.what()};
  }
  return std::nullopt;
}

}  // namespace hbmpc::mpc_server
