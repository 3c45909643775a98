// hbmpc: the user's entry point.
//   hbmpc run SCENARIO.yaml [--set key=value]... [--out DIR]
// runs one episode with sim_server, mpc_server and task_manager as separate processes on a bus of
// its own (inside a private network namespace when it has the rights), and prints the result.
//   hbmpc eval CAMPAIGN.yaml --out DIR [...]
// runs an evaluation campaign (launcher/eval.h); hbmpc_eval does the work.

#include <spdlog/spdlog.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>

#include "bus/logging.h"
#include "bus/stop_signal.h"
#include "launcher/run.h"
#include "scenario/scenario.h"

namespace {

namespace fs = std::filesystem;

// Re-executes this command inside scripts/private-bus (a private network namespace) unless it
// already runs in one. Without the rights for a namespace it goes on, on a bus of its own port
// with TTL 0 (which keeps multicast on this host).
void EnterPrivateBus(int argc, char** argv) {
  const char* inside = std::getenv("HBMPC_PRIVATE_BUS");
  if (inside != nullptr && std::string(inside) == "1") return;
  const std::string script = std::string(HBMPC_SOURCE_DIR) + "/scripts/private-bus";
  const bool can = geteuid() == 0 || std::system("unshare -rn true >/dev/null 2>&1") == 0;
  if (!can || !fs::exists(script)) {
    spdlog::warn(
        "no private network namespace (needs root or user namespaces): using a bus of "
        "this run's own port with ttl=0");
    return;
  }
  std::vector<char*> args = {const_cast<char*>(script.c_str())};
  const std::string self = fs::read_symlink("/proc/self/exe").string();
  args.push_back(const_cast<char*>(self.c_str()));
  for (int i = 1; i < argc; ++i) args.push_back(argv[i]);
  args.push_back(nullptr);
  execv(script.c_str(), args.data());
  spdlog::warn("could not enter a private network namespace; going on without one");
}

std::string GitCommit() {
  const std::string cmd = std::string("git -C ") + HBMPC_SOURCE_DIR +
                          " describe --always --dirty --abbrev=12 2>/dev/null";
  std::string out;
  if (FILE* pipe = popen(cmd.c_str(), "r")) {
    char buf[128];
    while (fgets(buf, sizeof(buf), pipe)) out += buf;
    pclose(pipe);
  }
  while (!out.empty() && (out.back() == '\n' || out.back() == ' ')) out.pop_back();
  return out.empty() ? "unknown" : out;
}

// `hbmpc eval ...` is `hbmpc_eval ...` (beside this executable), so that its options and help are
// its own.
[[noreturn]] void HandOverToEval(int argc, char** argv) {
  const std::string eval =
      (fs::read_symlink("/proc/self/exe").parent_path() / "hbmpc_eval").string();
  std::vector<char*> args = {const_cast<char*>(eval.c_str())};
  for (int i = 2; i < argc; ++i) args.push_back(argv[i]);
  args.push_back(nullptr);
  execv(eval.c_str(), args.data());
  spdlog::error("hbmpc eval: cannot start {} (build the hbmpc_eval target)", eval);
  std::exit(2);
}

}  // namespace

int main(int argc, char** argv) {
  using namespace hbmpc;
  bus::LogToStderr("hbmpc");
  if (argc >= 2 && std::string(argv[1]) == "eval") HandOverToEval(argc, argv);
  CLI::App app{"hbmpc: MPC for the Unitree H1 on HumanoidBench"};
  app.require_subcommand(1);
  CLI::App* run = app.add_subcommand("run", "run one episode from a scenario file");
  std::string scenario_path, out_dir;
  std::vector<std::string> overrides;
  bool quiet = false;
  run->add_option("scenario", scenario_path, "scenario YAML (see scenarios/)")->required();
  run->add_option("--set", overrides, "override a scenario key: key=value (repeatable)");
  run->add_option("--out", out_dir, "output folder (default: runs/<scenario>-<time>)");
  run->add_flag("--quiet", quiet, "no live progress line");
  // Listed for --help only; HandOverToEval takes `eval` before parsing.
  app.add_subcommand("eval", "run an evaluation campaign (hbmpc eval --help)");
  CLI11_PARSE(app, argc, argv);

  scenario::Scenario scenario;
  try {
    scenario = scenario::LoadScenario(scenario_path, overrides);
  } catch (const scenario::ScenarioError& e) {
    spdlog::error("{}", e.what());
    return 2;
  }
  EnterPrivateBus(argc, argv);
  bus::InstallStopSignals();

  if (out_dir.empty()) {
    char stamp[32];
    const std::time_t now = std::time(nullptr);
    std::strftime(stamp, sizeof(stamp), "%Y%m%d-%H%M%S", std::localtime(&now));
    out_dir = "runs/" + fs::path(scenario_path).stem().string() + "-" + stamp;
  }
  launcher::RunOptions options;
  options.out_dir = out_dir;
  options.bin_dir = fs::read_symlink("/proc/self/exe").parent_path().string();
  options.lcm_url = "udpm://239.255.76.67:" + std::to_string(7700 + getpid() % 20000) + "?ttl=0";
  options.git_commit = GitCommit();
  options.progress = !quiet;
  try {
    const int code = launcher::RunScenario(scenario, options);
    if (code != 0) return code;
    std::ifstream in(fs::path(out_dir) / "summary.json");
    const nlohmann::json s = nlohmann::json::parse(in);
    std::printf(
        "%s %s %s/%s: score %.1f (%.1f per 1000 steps) over %lld steps, %s, rtf %.2f, "
        "planner %.1f ms/iteration; summary %s/summary.json, log %s/run.lcmlog\n",
        scenario.task.c_str(), scenario.protocol.c_str(), scenario.planner.c_str(),
        scenario.cost.c_str(), s["score"].get<double>(), s["score_per_1000"].get<double>(),
        static_cast<long long>(s["env_steps"].get<int64_t>()),
        s["terminated_by"].get<std::string>().c_str(), s["realtime_factor"].get<double>(),
        s["planner_ms_median"].get<double>(), out_dir.c_str(), out_dir.c_str());
    return 0;
  } catch (const std::exception& e) {
    spdlog::error("hbmpc run: {}", e.what());
    return 2;
  }
}
