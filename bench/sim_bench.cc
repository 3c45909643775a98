// Sim benchmark: bare mj_step rate on a scene versus sim_server's free-running rate with a constant
// plan, measured side by side in one run (interleaved repetitions, medians). Both follow the same
// trajectory — the same seeded reset, the keyframe posture held — so they do the same physics.
// A third sim_server run publishes a state and a sensor message (--publish-sensors, default noise)
// every step: what sensors cost the realtime sim.
//
// Run inside a private network namespace: scripts/private-bus build/bin/sim_bench [--out FILE]

#include <spdlog/spdlog.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <vector>

#include "bus/clock.h"
#include "bus/logging.h"
#include "model/model.h"
#include "model/reset.h"
#include "tests/support/process.h"

namespace {

using namespace hbmpc;

double Median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

// The posture the scripted planner's constant plan holds: the keyframe's joint angles.
std::vector<double> KeyframePosture(const mjModel* m) {
  const int key = model::RequireId(m, mjOBJ_KEY, "home");
  std::vector<double> posture(m->nu);
  for (int i = 0; i < m->nu; ++i) {
    posture[i] = m->key_qpos[key * m->nq + m->jnt_qposadr[m->actuator_trnid[2 * i]]];
  }
  return posture;
}

double BareStepsPerSecond(const mjModel* m, int64_t seed, int64_t steps) {
  model::DataPtr d = model::MakeData(m);
  model::ResetToKeyframe(m, d.get(), "home", static_cast<uint64_t>(seed), 0.01);
  const std::vector<double> posture = KeyframePosture(m);
  std::copy(posture.begin(), posture.end(), d->ctrl);
  const double start = bus::MonotonicSeconds();
  for (int64_t i = 0; i < steps; ++i) mj_step(m, d.get());
  return static_cast<double>(steps) / (bus::MonotonicSeconds() - start);
}

nlohmann::json ServerRun(const std::string& scene, int64_t seed, double sim_seconds,
                         int publish_every, bool sensors, int port, const std::string& tmp) {
  const std::string url = "udpm://239.255.76.67:" + std::to_string(port) + "?ttl=0";
  testing::Process planner({testing::BinPath("scripted_planner"), "--lcm-url", url, "--scene",
                            scene, "--mode", "constant"},
                           tmp + "/planner.log");
  usleep(300000);  // let the planner subscribe before the sim publishes its first state
  const std::string summary = tmp + "/sim_summary.json";
  std::vector<std::string> argv = {testing::BinPath("sim_server"),
                                   "--lcm-url",
                                   url,
                                   "--scene",
                                   scene,
                                   "--clock",
                                   "lockstep",
                                   "--plan-every",
                                   "100000000",
                                   "--publish-every",
                                   std::to_string(publish_every),
                                   "--autostart",
                                   "--seed",
                                   std::to_string(seed),
                                   "--max-sim-seconds",
                                   std::to_string(sim_seconds),
                                   "--summary-json",
                                   summary};
  if (sensors) argv.push_back("--publish-sensors");
  testing::Process sim(argv, tmp + "/sim.log");
  const auto status = sim.Wait(600);
  planner.Stop();
  if (!status || *status != 0)
    throw std::runtime_error("sim_server failed; see " + tmp + "/sim.log");
  std::ifstream in(summary);
  return nlohmann::json::parse(in);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"sim_bench: bare mj_step rate vs sim_server free-running with a constant plan"};
  std::string scene = "stand";
  double sim_seconds = 40;
  int repeats = 5;
  int64_t seed = 1;
  std::string out;
  std::string tmp = "/tmp";
  app.add_option("--scene", scene)->capture_default_str();
  app.add_option("--sim-seconds", sim_seconds)->capture_default_str();
  app.add_option("--repeats", repeats)->capture_default_str();
  app.add_option("--out", out, "write the JSON report here too");
  app.add_option("--tmp", tmp, "folder for logs")->capture_default_str();
  CLI11_PARSE(app, argc, argv);
  bus::LogToStderr("sim_bench");

  try {
    model::ModelPtr m = model::LoadModel(model::ResolveScene(scene));
    const int64_t steps = static_cast<int64_t>(std::llround(sim_seconds / m->opt.timestep));
    std::vector<double> bare, server_10, server_1, server_sensors, sensors_us;
    for (int r = 0; r < repeats; ++r) {
      bare.push_back(BareStepsPerSecond(m.get(), seed, steps));
      for (const auto& [publish_every, sensors] : {std::pair{10, false}, {1, false}, {1, true}}) {
        const nlohmann::json s =
            ServerRun(scene, seed, sim_seconds, publish_every, sensors, 7801 + r, tmp);
        const double busy =
            s["wall_seconds"].get<double>() - s["lockstep_wait_seconds"].get<double>();
        const double rate = s["physics_steps"].get<double>() / busy;
        (sensors ? server_sensors : publish_every == 10 ? server_10 : server_1).push_back(rate);
        if (sensors) sensors_us.push_back(s["sensors_us_per_step"].get<double>());
      }
      spdlog::info(
          "repeat {}: bare {:.0f}, sim_server {:.0f} (state every 10 steps), {:.0f} "
          "(every step), {:.0f} (state and sensors every step; sensors {:.1f} us a step) steps/s",
          r, bare.back(), server_10.back(), server_1.back(), server_sensors.back(),
          sensors_us.back());
    }
    const nlohmann::json report = {
        {"benchmark", "sim"},
        {"scene", scene},
        {"steps_per_run", steps},
        {"repeats", repeats},
        {"bare_mj_step_steps_per_second_median", Median(bare)},
        {"sim_server_steps_per_second_median", Median(server_10)},
        {"sim_server_publish_every_step_steps_per_second_median", Median(server_1)},
        {"ratio_sim_server_to_bare", Median(server_10) / Median(bare)},
        {"ratio_sim_server_publish_every_step_to_bare", Median(server_1) / Median(bare)},
        {"sim_server_with_sensors_steps_per_second_median", Median(server_sensors)},
        {"ratio_with_sensors_to_without", Median(server_sensors) / Median(server_1)},
        {"sensors_us_per_step_median", Median(sensors_us)},
        {"target_ratio", 0.9},
        {"bare_all", bare},
        {"sim_server_all", server_10},
        {"sim_server_publish_every_step_all", server_1},
        {"sim_server_with_sensors_all", server_sensors},
        {"sensors_us_per_step_all", sensors_us},
    };
    std::cout << report.dump(2) << std::endl;
    if (!out.empty()) std::ofstream(out) << report.dump(2) << "\n";
    return 0;
  } catch (const std::exception& e) {
    spdlog::error("sim_bench: {}", e.what());
    return 1;
  }
}
