// mpc_server: a planner on an LCM bus. It plans from the states sim_server publishes and answers
// with plans (and planner status), for the task and cost the episode commands name.

#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <cstdio>
#include <map>
#include <thread>

#include "bus/bus.h"
#include "bus/channels.h"
#include "bus/json_flag.h"
#include "bus/logging.h"
#include "bus/name_value_flag.h"
#include "bus/stop_signal.h"
#include "costs/task_cost.h"
#include "model/model.h"
#include "model/mujoco_log.h"
#include "mpc_server/check_config.h"
#include "mpc_server/planner_factory.h"
#include "mpc_server/server.h"
#include "mpc_server/thread_pool.h"
#include "plant/plant.h"

namespace {

// --planner-model's JSON as a plant spec; a bad one names the flag and the key.
hbmpc::plant::PlantSpec ParsePlannerModel(const std::string& text) {
  const nlohmann::json j = hbmpc::bus::ParseJsonFlag("--planner-model", text);
  try {
    return hbmpc::plant::PlantSpecFromJson(j);
  } catch (const hbmpc::plant::PlantError& e) {
    throw hbmpc::plant::PlantError("--planner-model: " + std::string(e.what()));
  }
}

}  // namespace
#include "realtime_resources/flags.h"

int main(int argc, char** argv) {
  using namespace hbmpc;
  CLI::App app{"mpc_server: iLQG or predictive-sampling MPC for hbmpc on an LCM bus"};
  std::string scene, planner_name = "ilqg", mode = "lockstep";
  int threads = 0;
  std::vector<std::string> setting_args;
  std::string lcm_url;
  bus::Channels channels;
  mpc_server::MpcServerConfig config;
  app.add_option("--scene", scene, "scene the sim runs (default: the task's)");
  app.add_option("--planner", planner_name, "ilqg | sampling")->capture_default_str();
  app.add_option("--mode", mode, "lockstep | realtime")->capture_default_str();
  app.add_option("--iterations", config.iterations, "lockstep: iterations per state")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.add_option("--threads", threads, "planner threads (0: all hardware threads)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  app.add_option("--task", config.task, "task until an episode command names one")
      ->capture_default_str();
  app.add_option("--cost", config.cost, "cost variant until an episode command names one")
      ->capture_default_str();
  app.add_option("--setting", setting_args, "planner setting name=value (repeatable)");
  bool no_latency_compensation = false;
  app.add_flag("--no-latency-compensation", no_latency_compensation,
               "plan from the received state, not from it rolled forward by the delay");
  bool split_iteration = false;
  app.add_flag(
      "--split-iteration", split_iteration,
      "realtime: take the newest state between an iteration's halves (real-time iteration)");
  bool fresh_state = false;
  app.add_flag("--fresh-state", fresh_state,
               "realtime: start each iteration on a state that arrived after the last plan");
  app.add_option("--plan-delay-steps", config.plan_delay_steps,
                 "lockstep: physics steps the sim holds each plan back (its --plan-delay-steps); "
                 "the planner compensates by as many unless --no-latency-compensation")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  app.add_option("--plan-budget-ms", config.plan_budget_ms,
                 "realtime: a plan's time budget; slower plans make the planner do less "
                 "(mpc_server/degradation.h). 0: off")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  std::string check_config;
  auto* check_option =
      app.add_option("--check-config", check_config,
                     "all | cost: build the cost (with --cost-param) and, for all, the planner on "
                     "the scene, print what is refused (mpc_server/check_config.h) and exit: 0 "
                     "fits, 2 refused")
          ->check(CLI::IsMember({"all", "cost"}));
  std::vector<std::string> cost_param_args;
  app.add_option("--cost-param", cost_param_args,
                 "with --check-config: cost parameter name=value to check (repeatable)")
      ->needs(check_option);
  std::string planner_model_json;
  app.add_option("--planner-model", planner_model_json,
                 "changes to the planner's model only (plant/README.md's keys as JSON, e.g. "
                 "'{\"friction\": 0.5}' to plan on a slippery floor); plans keep the scene's "
                 "interface fingerprint, so they still apply to the sim");
  realtime_resources::Flags realtime_flags;
  realtime_resources::AddFlags(&app, &realtime_flags);
  bus::AddBusFlags(&app, &lcm_url, &channels);
  CLI11_PARSE(app, argc, argv);
  bus::LogToStderr("mpc_server");
  model::RouteMuJoCoMessagesToLog();

  try {
    config.mode = mpc_server::ParseMode(mode);
    if (config.plan_budget_ms > 0 && config.mode != mpc_server::Mode::kRealtime) {
      throw std::invalid_argument(
          "--plan-budget-ms degrades realtime plans: it needs --mode realtime");
    }
    config.compensate_latency = !no_latency_compensation;
    config.split_iteration = split_iteration;
    config.fresh_state = fresh_state;
    const std::map<std::string, double> settings =
        bus::ParseNameValueFlags("--setting", setting_args);
    model::ModelPtr model =
        model::LoadModel(model::ResolveScene(scene.empty() ? config.task : scene));
    if (!planner_model_json.empty()) {
      const plant::PlantSpec planner_model = ParsePlannerModel(planner_model_json);
      plant::ApplyPlant(planner_model, model.get());
      spdlog::info("mpc_server: planning on a changed model {}",
                   plant::Describe(planner_model).dump());
    }
    if (!check_config.empty()) {
      const mpc_server::ConfigToCheck to_check{
          config.task,
          config.cost,
          bus::ParseNameValueFlags("--cost-param", cost_param_args),
          check_config == "all",
          planner_name,
          settings};
      if (const auto refusal = mpc_server::CheckConfig(model.get(), to_check)) {
        std::printf("%s\n", refusal->Line().c_str());
        return 2;
      }
      return 0;
    }
    const realtime_resources::Request resources = realtime_resources::ParseFlags(realtime_flags);
    // Before the pool starts its threads, which inherit the scheduling and affinity.
    const realtime_resources::Granted granted = realtime_resources::ApplyAndWarn(resources);
    std::unique_ptr<mpc_server::Planner> planner =
        mpc_server::MakePlanner(planner_name, model.get(), settings);
    if (threads == 0) threads = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
    mpc_server::ThreadPool pool(threads);
    realtime_resources::LogReport("mpc_server", resources, granted, /*threads=*/true);
    bus::Bus bus(lcm_url);
    bus::InstallStopSignals();
    const mjModel* m = model.get();
    mpc_server::MpcServer server(config, channels, &bus, m, planner.get(), &pool,
                                 [m](const std::string& task, const std::string& variant) {
                                   return costs::MakeTaskCost(m, task, variant);
                                 });
    spdlog::info("mpc_server: {} planner, {} mode, {} threads, bus {}", planner_name, mode, threads,
                 lcm_url);
    return server.Run();
  } catch (const std::exception& e) {
    spdlog::error("mpc_server: {}", e.what());
    return 2;
  }
}
