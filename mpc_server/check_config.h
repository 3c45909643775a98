#pragma once
// `mpc_server --check-config`: the cost and the planner built on the scene exactly as the process
// would build them, only to say whether they fit — so that `hbmpc run` refuses a bad scenario
// before it starts anything, with the planner's and the cost's own words, without linking either.
//
// On the command line the answer is the exit status (0: fits, 2: refused) and, when refused, the
// last thing it prints on stdout, at the start of a line:
//   refused FLAG[ NAME]: WHY
// (WHY runs to the end of the output: it may be several lines, e.g. each sensor a cost misses).
// FLAG is the flag whose value is refused: --cost (the cost variant does not fit the task on this
// scene), --cost-param NAME (the cost has no such parameter or refuses its value), --setting (the
// planner refuses a setting).

#include <mujoco/mujoco.h>

#include <map>
#include <optional>
#include <string>

namespace hbmpc::mpc_server {

struct ConfigToCheck {
  std::string task;
  std::string cost;
  std::map<std::string, double> cost_parameters;
  bool check_planner = true;  // false: the cost only (a run whose planner is not mpc_server's)
  std::string planner;
  std::map<std::string, double> settings;
};

struct ConfigRefusal {
  std::string flag;  // --cost, --cost-param or --setting
  std::string name;  // the parameter's name for --cost-param, else empty
  std::string why;

  // What mpc_server --check-config prints: "refused FLAG[ NAME]: WHY".
  std::string Line() const;
};

// std::nullopt when the cost (with its parameters) and the planner (with its settings) build on m.
std::optional<ConfigRefusal> CheckConfig(const mjModel* m, const ConfigToCheck& config);

}  // namespace hbmpc::mpc_server
