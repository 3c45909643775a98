#include "bus/channels.h"

#include <CLI/CLI.hpp>
#include <cstdlib>

namespace hbmpc::bus {

std::string DefaultLcmUrl() {
  if (const char* env = std::getenv("LCM_DEFAULT_URL"); env != nullptr && *env != '\0') return env;
  return "udpm://239.255.76.67:7667?ttl=0";
}

void AddBusFlags(CLI::App* app, std::string* lcm_url, Channels* channels) {
  *lcm_url = DefaultLcmUrl();
  app->add_option("--lcm-url", *lcm_url,
                  "LCM bus URL; ttl=0 keeps traffic on this host (default: $LCM_DEFAULT_URL or "
                  "LCM's default)")
      ->capture_default_str();
  app->add_option("--state-channel", channels->state)->capture_default_str();
  app->add_option("--plan-channel", channels->plan)->capture_default_str();
  app->add_option("--episode-command-channel", channels->episode_command)->capture_default_str();
  app->add_option("--episode-status-channel", channels->episode_status)->capture_default_str();
  app->add_option("--planner-status-channel", channels->planner_status)->capture_default_str();
  app->add_option("--heartbeat-channel", channels->heartbeat)->capture_default_str();
  app->add_option("--run-metadata-channel", channels->run_metadata)->capture_default_str();
  app->add_option("--disturbance-channel", channels->disturbance)->capture_default_str();
  app->add_option("--sensors-channel", channels->sensors)->capture_default_str();
}

}  // namespace hbmpc::bus
