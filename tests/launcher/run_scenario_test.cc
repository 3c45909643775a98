// `hbmpc run` as a user runs it: real processes, a summary with the documented keys, clear errors
// and nothing left behind.

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "tests/support/process.h"

namespace hbmpc {
namespace {

namespace fs = std::filesystem;

std::string TempDir(const std::string& name) {
  const fs::path dir =
      fs::temp_directory_path() / ("hbmpc_run_test_" + std::to_string(getpid())) / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir.string();
}

// Runs `hbmpc run` and returns its exit status; stdout+stderr go to DIR/hbmpc.log.
int Hbmpc(const std::vector<std::string>& args, const std::string& dir) {
  std::vector<std::string> argv = {testing::BinPath("hbmpc"), "run"};
  argv.insert(argv.end(), args.begin(), args.end());
  testing::Process p(argv, dir + "/hbmpc.log");
  return p.Wait(300).value_or(-1);
}

std::string Slurp(const std::string& path) {
  std::ifstream in(path);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

// No process of this test's run is still alive (they all carry the output folder in their flags).
bool NothingLeftBehind(const std::string& dir) {
  for (const auto& entry : fs::directory_iterator("/proc")) {
    const std::string cmdline = Slurp(entry.path().string() + "/cmdline");
    if (cmdline.find(dir) != std::string::npos &&
        entry.path().filename() != std::to_string(getpid())) {
      return false;
    }
  }
  return true;
}

TEST(HbmpcRun, RunsAnEpisodeAndWritesTheSummary) {
  const std::string dir = TempDir("ok");
  std::ofstream(dir + "/stand.yaml")
      << "task: stand\nplanner: scripted\nepisode_seconds: 1\nseed: 3\n";
  ASSERT_EQ(Hbmpc({dir + "/stand.yaml", "--out", dir + "/out", "--quiet"}, dir), 0)
      << Slurp(dir + "/hbmpc.log");
  std::ifstream in(dir + "/out/summary.json");
  const nlohmann::json s = nlohmann::json::parse(in);
  for (const char* key :
       {"score", "score_per_1000", "fell", "success", "targets_reached", "smoothness",
        "realtime_factor", "planner_ms_median", "wall_seconds", "terminated_by"}) {
    EXPECT_TRUE(s.contains(key)) << key;
  }
  EXPECT_EQ(s["task"], "stand");
  EXPECT_EQ(s["seed"], 3);
  EXPECT_EQ(s["env_steps"], 50);  // 1 s of 0.02 s protocol steps
  EXPECT_EQ(s["terminated_by"], "time_limit");
  EXPECT_EQ(s["reward_steps_missed"], 0);
  EXPECT_EQ(s["state_source"], "truth");
  EXPECT_TRUE(fs::exists(dir + "/out/scenario.yaml"));
  EXPECT_NE(Slurp(dir + "/out/scenario.yaml").find("state_source: truth\n"), std::string::npos);
  EXPECT_TRUE(fs::exists(dir + "/out/logs/sim_server.log"));
  const std::string out = Slurp(dir + "/hbmpc.log");
  EXPECT_NE(out.find("stand humanoidbench scripted/shaped: score"), std::string::npos) << out;
  EXPECT_TRUE(NothingLeftBehind(dir));
}

TEST(HbmpcRun, ABadScenarioIsAClearErrorWithExitCodeTwoAndStartsNothing) {
  const std::string dir = TempDir("bad");
  std::ofstream(dir + "/bad.yaml") << "task: stand\niterations: 0\n";
  EXPECT_EQ(Hbmpc({dir + "/bad.yaml", "--out", dir + "/out"}, dir), 2);
  const std::string out = Slurp(dir + "/hbmpc.log");
  EXPECT_NE(out.find("bad.yaml: key 'iterations'"), std::string::npos) << out;
  EXPECT_NE(out.find("[1, 10000]"), std::string::npos) << out;
  EXPECT_FALSE(fs::exists(dir + "/out"));
  EXPECT_TRUE(NothingLeftBehind(dir));
}

// state_source: estimator needs the state_estimator binary: a build without it (here a folder
// with every other executable of the run) is a clear error naming it, exit 1, and nothing starts.
TEST(HbmpcRun, OnTheEstimatorWithoutItsBinaryIsAnErrorNamingItAndStartsNothing) {
  const std::string dir = TempDir("no_estimator");
  const fs::path bin = fs::path(dir) / "bin";
  fs::create_directories(bin);
  // A copy, not a link: hbmpc finds the others beside /proc/self/exe.
  fs::copy_file(testing::BinPath("hbmpc"), bin / "hbmpc");
  for (const char* name :
       {"mpc_server", "sim_server", "task_manager", "scripted_planner", "logger"}) {
    fs::create_symlink(testing::BinPath(name), bin / name);
  }
  std::ofstream(dir + "/est.yaml")
      << "task: stand\nplanner: scripted\nepisode_seconds: 1\nstate_source: estimator\n";
  testing::Process p({(bin / "hbmpc").string(), "run", dir + "/est.yaml", "--out", dir + "/out"},
                     dir + "/hbmpc.log");
  EXPECT_EQ(p.Wait(60).value_or(-1), 1);
  const std::string out = Slurp(dir + "/hbmpc.log");
  EXPECT_NE(
      out.find("needs state_estimator, and there is no " + (bin / "state_estimator").string()),
      std::string::npos)
      << out;
  EXPECT_NE(out.find("cmake --build build --target state_estimator"), std::string::npos) << out;
  EXPECT_FALSE(fs::exists(dir + "/out"));
  EXPECT_TRUE(NothingLeftBehind(dir));
}

// Settings the planner refuses are a configuration error like any other: found before anything
// starts (exit 2), not after mpc_server has come up and died. (A process that dies during a run is
// exit 1: tests/reliability/process_loss_test.cc.)
TEST(HbmpcRun, PlannerSettingsThePlannerRefusesAreAConfigurationError) {
  const std::string dir = TempDir("broken");
  std::ofstream(dir + "/broken.yaml")
      << "task: stand\nplanner: ilqg\nplanner_settings: {horizon: -1}\n"
         "episode_seconds: 1\ntimeout_seconds: 60\n";
  EXPECT_EQ(Hbmpc({dir + "/broken.yaml", "--out", dir + "/out", "--quiet"}, dir), 2);
  const std::string out = Slurp(dir + "/hbmpc.log");
  EXPECT_NE(out.find("broken.yaml: key 'planner_settings' (planner ilqg)"), std::string::npos)
      << out;
  EXPECT_NE(out.find("horizon"), std::string::npos) << out;
  std::ofstream(dir + "/unknown.yaml") << "task: stand\nplanner: sampling\n"
                                          "planner_settings: {num_candidate: 8}\n";
  EXPECT_EQ(Hbmpc({dir + "/unknown.yaml", "--out", dir + "/out2", "--quiet"}, dir), 2);
  EXPECT_NE(Slurp(dir + "/hbmpc.log").find("num_candidate"), std::string::npos);
  EXPECT_FALSE(fs::exists(dir + "/out/summary.json"));
  EXPECT_TRUE(NothingLeftBehind(dir));
}

// plan_delay_steps reproduces mpc_server's latency in lockstep; anywhere else it would be ignored
// silently, so it is refused before anything starts.
TEST(HbmpcRun, APlanDelayOutsideLockstepIsAConfigurationError) {
  const std::string dir = TempDir("delay");
  std::ofstream(dir + "/delay.yaml") << "task: stand\nclock: realtime\nplan_delay_steps: 11\n";
  EXPECT_EQ(Hbmpc({dir + "/delay.yaml", "--out", dir + "/out", "--quiet"}, dir), 2);
  const std::string out = Slurp(dir + "/hbmpc.log");
  EXPECT_NE(out.find("delay.yaml: key 'plan_delay_steps'"), std::string::npos) << out;
  EXPECT_NE(out.find("clock realtime"), std::string::npos) << out;
  EXPECT_FALSE(fs::exists(dir + "/out/summary.json"));
  EXPECT_TRUE(NothingLeftBehind(dir));
}

// realtime_resources: each process applies its own and reports what it got, which hbmpc run reads
// back into summary.json. Nice values at the top of the range, which any process may take.
TEST(HbmpcRun, WhatEachProcessGotOfItsRealtimeResourcesGoesIntoTheSummary) {
  const std::string dir = TempDir("resources");
  std::ofstream(dir + "/stand.yaml")
      << "task: stand\nepisode_seconds: 0.1\ntimeout_seconds: 120\n"
         "realtime_resources: {priority: {sim: nice:17, planner: nice:18, task_manager: "
         "nice:19}}\n";
  ASSERT_EQ(Hbmpc({dir + "/stand.yaml", "--out", dir + "/out", "--quiet"}, dir), 0)
      << Slurp(dir + "/hbmpc.log");
  std::ifstream in(dir + "/out/summary.json");
  const nlohmann::json r = nlohmann::json::parse(in)["realtime_resources"];
  const std::vector<std::pair<std::string, int>> processes = {
      {"sim_server", 17}, {"mpc_server", 18}, {"task_manager", 19}};
  for (const auto& [process, nice] : processes) {
    SCOPED_TRACE(process);
    ASSERT_TRUE(r.contains(process)) << r.dump();
    const nlohmann::json& p = r[process];
    EXPECT_EQ(p["requested"]["priority"], "nice:" + std::to_string(nice));
    EXPECT_EQ(p["requested"]["lock_memory"], false);
    EXPECT_EQ(p["granted"]["policy"], "other");
    EXPECT_EQ(p["granted"]["nice"], nice);
    EXPECT_EQ(p["warnings"], nlohmann::json::array());
    EXPECT_EQ(p["threads_alike"], p["threads"]);  // mpc_server's pool threads inherited it
  }
  EXPECT_NE(Slurp(dir + "/out/scenario.yaml")
                .find("priority: {sim: nice:17, planner: nice:18, task_manager: nice:19}"),
            std::string::npos);
  EXPECT_TRUE(NothingLeftBehind(dir));
}

}  // namespace
}  // namespace hbmpc
