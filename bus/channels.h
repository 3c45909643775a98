#pragma once
// Channel names of one hbmpc system. Every process takes them as flags (--state-channel, ...), so a
// lab can run several systems on one bus or bridge channels between machines.

#include <string>

namespace CLI {
class App;
}

namespace hbmpc::bus {

struct Channels {
  std::string state = "HBMPC_STATE";
  std::string plan = "HBMPC_PLAN";
  std::string episode_command = "HBMPC_EPISODE_COMMAND";
  std::string episode_status = "HBMPC_EPISODE_STATUS";
  std::string planner_status = "HBMPC_PLANNER_STATUS";
  std::string heartbeat = "HBMPC_HEARTBEAT";
  std::string run_metadata = "HBMPC_RUN_METADATA";
  std::string disturbance = "HBMPC_DISTURBANCE";  // sim_server: one disturbance_t as each starts
  std::string sensors = "HBMPC_SENSORS";          // sim_server / robot driver: robot_sensors_t
};

// Where a state estimator publishes its robot_state_t (state_estimator's --state-channel): with
// `state_source: estimator` the planner reads it instead of HBMPC_STATE; the task manager never
// does (the score is the sim's truth).
inline constexpr const char* kStateEstimateChannel = "HBMPC_STATE_ESTIMATE";

// Adds --lcm-url and one --<name>-channel flag per channel.
void AddBusFlags(CLI::App* app, std::string* lcm_url, Channels* channels);

// The default bus: LCM's own default (udpm://239.255.76.67:7667?ttl=0) or $LCM_DEFAULT_URL.
std::string DefaultLcmUrl();

}  // namespace hbmpc::bus
