// `hbmpc eval` as a user runs it, on a small campaign of scripted 1 s episodes: every run done,
// resumed runs not repeated, --list lines that run on their own, and two shards run through GNU
// parallel merging into the report a single machine makes.

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "tests/support/process.h"

namespace hbmpc {
namespace {

namespace fs = std::filesystem;

const fs::path& Root() {
  static const fs::path root =
      fs::temp_directory_path() / ("hbmpc_eval_test_" + std::to_string(getpid()));
  return root;
}

std::string Slurp(const fs::path& path) {
  std::ifstream in(path);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

// Runs a shell line with its output in log; returns the exit status.
int Shell(const std::string& line, const fs::path& log) {
  testing::Process p({"/bin/bash", "-c", line}, log.string());
  return p.Wait(600).value_or(-1);
}

std::string Eval(const std::string& args) {
  return testing::BinPath("hbmpc") + " eval " + (Root() / "campaign.yaml").string() + " " + args;
}

// The task is no axis here, so the ids leave it out.
const std::vector<std::string> kIds = {"shaped-seed0", "shaped-seed1", "hb-seed0", "hb-seed1"};

// The report's episode-dependent part (Table 2 is wall-clock time and differs between runs).
std::string DeterministicPart(const fs::path& report) {
  const std::string text = Slurp(report);
  return text.substr(0, text.find("## Table 2"));
}

class HbmpcEval : public ::testing::Test {
 protected:
  // One single-machine campaign for all the tests: 2 costs × 2 seeds of a scripted Stand.
  static void SetUpTestSuite() {
    fs::remove_all(Root());
    fs::create_directories(Root());
    std::ofstream(Root() / "base.yaml") << "task: stand\nplanner: scripted\nepisode_seconds: 1\n";
    std::ofstream(Root() / "campaign.yaml")
        << "name: test\nbase: base.yaml\naxes:\n  cost: [shaped, hb]\n  seed: [0, 1]\n";
    single_status_ =
        Shell(Eval("--out " + (Root() / "single").string() + " --jobs 2"), Root() / "single.log");
  }
  static inline int single_status_ = -1;
};

TEST_F(HbmpcEval, RunsEveryRunAndWritesTheReport) {
  ASSERT_EQ(single_status_, 0) << Slurp(Root() / "single.log");
  for (const auto& id : kIds) {
    const fs::path summary = Root() / "single/runs" / id / "summary.json";
    ASSERT_TRUE(fs::exists(summary)) << id;
    std::ifstream in(summary);
    const nlohmann::json s = nlohmann::json::parse(in);
    EXPECT_EQ(s["seed"], id.back() - '0');
    EXPECT_EQ(s["cost"], id.rfind("hb-", 0) == 0 ? "hb" : "shaped");
    EXPECT_EQ(s["env_steps"], 50);
  }
  const std::string report = Slurp(Root() / "single/report.md");
  EXPECT_NE(report.find("4 of 4 runs done."), std::string::npos) << report;
  EXPECT_NE(report.find("| stand | scripted/shaped | 2 |"), std::string::npos) << report;
  EXPECT_NE(report.find("| stand | scripted/hb | 2 |"), std::string::npos) << report;
  EXPECT_NE(report.find("## Table 1"), std::string::npos);
  EXPECT_TRUE(fs::exists(Root() / "single/report_data.json"));
  // One filmstrip per method, from its lowest seed.
  EXPECT_NE(report.find("## Filmstrips"), std::string::npos) << report;
  for (const char* png : {"filmstrip_stand_scripted_shaped_humanoidbench.png",
                          "filmstrip_stand_scripted_hb_humanoidbench.png"}) {
    EXPECT_TRUE(fs::exists(Root() / "single" / png)) << png << "\n" << report;
    EXPECT_NE(report.find(std::string("](") + png + ")"), std::string::npos) << report;
  }
  EXPECT_NE(report.find("seed 0 (t = 0,"), std::string::npos) << report;
}

TEST_F(HbmpcEval, ResumingSkipsDoneRunsAndRedoesMissingAndStoppedOnes) {
  ASSERT_EQ(single_status_, 0);
  const fs::path dir = Root() / "resume";
  fs::copy(Root() / "single", dir, fs::copy_options::recursive);
  const auto kept = fs::last_write_time(dir / "runs" / kIds[0] / "summary.json");
  fs::remove(dir / "runs" / kIds[3] / "summary.json");
  // An episode that a signal stopped part way is not a result: it runs again.
  const fs::path stopped = dir / "runs" / kIds[2] / "summary.json";
  std::string text = Slurp(stopped);
  const std::string ended = "\"terminated_by\": \"time_limit\"";
  ASSERT_NE(text.find(ended), std::string::npos) << text;
  text.replace(text.find(ended), ended.size(), "\"terminated_by\": \"stopped\"");
  std::ofstream(stopped) << text;
  ASSERT_EQ(Shell(Eval("--out " + dir.string() + " --quiet"), Root() / "resume.log"), 0)
      << Slurp(Root() / "resume.log");
  EXPECT_NE(Slurp(Root() / "resume.log").find("2 already done, 2 ran, 0 failed"), std::string::npos)
      << Slurp(Root() / "resume.log");
  EXPECT_EQ(fs::last_write_time(dir / "runs" / kIds[0] / "summary.json"), kept);
  EXPECT_TRUE(fs::exists(dir / "runs" / kIds[3] / "summary.json"));
  EXPECT_NE(Slurp(stopped).find(ended), std::string::npos);
  ASSERT_EQ(Shell(Eval("--out " + dir.string() + " --quiet"), Root() / "resume2.log"), 0);
  EXPECT_NE(Slurp(Root() / "resume2.log").find("4 already done, 0 ran"), std::string::npos);
}

TEST_F(HbmpcEval, ListedCommandsRunOnTheirOwn) {
  const fs::path dir = Root() / "listed";
  ASSERT_EQ(Shell(Eval("--out " + dir.string() + " --list --shard 2/4"), Root() / "list.log"), 0);
  std::istringstream lines(Slurp(Root() / "list.log"));
  std::vector<std::string> commands;
  for (std::string line; std::getline(lines, line);) commands.push_back(line);
  ASSERT_EQ(commands.size(), 1u) << Slurp(Root() / "list.log");  // the 2nd of 4 runs
  EXPECT_EQ(commands[0].find(testing::BinPath("hbmpc") + " run /"), 0u) << commands[0];
  // Run from another folder, so nothing relative to this test's folder can help it.
  ASSERT_EQ(Shell("cd / && " + commands[0], Root() / "listed.log"), 0)
      << Slurp(Root() / "listed.log");
  const fs::path summary = dir / "runs" / kIds[1] / "summary.json";
  ASSERT_TRUE(fs::exists(summary));
  std::ifstream in(summary);
  EXPECT_EQ(nlohmann::json::parse(in)["seed"], 1);
}

TEST_F(HbmpcEval, TwoShardsThroughGnuParallelMergeIntoTheSingleMachineReport) {
  if (!fs::exists("/usr/bin/parallel")) {
    GTEST_SKIP() << "GNU parallel is not installed (Debian package `parallel`; scripts/setup)";
  }
  ASSERT_EQ(single_status_, 0);
  const std::string shard_out = (Root() / "shard").string();
  ASSERT_EQ(Shell("parallel --will-cite --halt now,fail=1 " +
                      Eval("--out " + shard_out + "{} --shard {}/2 --quiet") + " ::: 1 2",
                  Root() / "parallel.log"),
            0)
      << Slurp(Root() / "parallel.log");
  // Each shard holds only its own runs: the 1st and 3rd, or the 2nd and 4th.
  EXPECT_TRUE(fs::exists(shard_out + "1/runs/" + kIds[2] + "/summary.json"));
  EXPECT_FALSE(fs::exists(shard_out + "1/runs/" + kIds[1]));
  EXPECT_TRUE(fs::exists(shard_out + "2/runs/" + kIds[3] + "/summary.json"));
  const fs::path merged = Root() / "merged";
  ASSERT_EQ(
      Shell(Eval("--out " + merged.string() + " --merge " + shard_out + "1 " + shard_out + "2"),
            Root() / "merge.log"),
      0)
      << Slurp(Root() / "merge.log");
  const std::string single = DeterministicPart(Root() / "single/report.md");
  EXPECT_NE(single.find("4 of 4 runs done."), std::string::npos);
  EXPECT_EQ(DeterministicPart(merged / "report.md"), single);
}

TEST_F(HbmpcEval, AFailedRunIsCountedNamedAndLeftNotDone) {
  const fs::path dir = Root() / "failing";
  fs::create_directories(dir);
  std::ofstream(dir / "campaign.yaml")
      << "name: failing\nbase: ../base.yaml\naxes: {scene: [stand, nowhere]}\n";
  const std::string line = testing::BinPath("hbmpc") + " eval " + (dir / "campaign.yaml").string() +
                           " --out " + (dir / "out").string() + " --quiet";
  EXPECT_EQ(Shell(line, dir / "eval.log"), 1) << Slurp(dir / "eval.log");
  const std::string log = Slurp(dir / "eval.log");
  EXPECT_NE(log.find("0 already done, 2 ran, 1 failed"), std::string::npos) << log;
  EXPECT_NE(
      log.find("run scenenowhere failed; see " + (dir / "out/runs/scenenowhere/eval.log").string()),
      std::string::npos)
      << log;
  EXPECT_TRUE(fs::exists(dir / "out/runs/scenestand/summary.json"));
  EXPECT_FALSE(fs::exists(dir / "out/runs/scenenowhere/summary.json"));
  EXPECT_NE(Slurp(dir / "out/report.md").find("1 of 2 runs done; not done: scenenowhere."),
            std::string::npos);
}

// campaigns/smoke.yaml, the one the README gives for a quick look: every task and cost once.
TEST(HbmpcSmokeCampaign, RunsEveryTaskAndCostIntoOneReport) {
  const fs::path out = Root() / "smoke";
  fs::create_directories(Root());
  const std::string line = testing::BinPath("hbmpc") +
                           " eval " HBMPC_SOURCE_DIR "/campaigns/smoke.yaml --out " + out.string() +
                           " --quiet";
  ASSERT_EQ(Shell(line, Root() / "smoke.log"), 0) << Slurp(Root() / "smoke.log");
  const std::string report = Slurp(out / "report.md");
  EXPECT_NE(report.find("6 of 6 runs done."), std::string::npos) << report;
  for (const char* task : {"stand", "walk", "push"}) {
    for (const char* cost : {"shaped", "hb"}) {
      const std::string row = std::string("| ") + task + " | scripted/" + cost + " | 1 |";
      EXPECT_NE(report.find(row), std::string::npos) << row << "\n" << report;
      const fs::path summary =
          out / "runs" / (std::string(task) + "-" + cost + "-seed0") / "summary.json";
      EXPECT_TRUE(fs::exists(summary)) << summary;
    }
  }
}

nlohmann::json ReadJson(const fs::path& path) {
  std::ifstream in(path);
  return nlohmann::json::parse(in);
}

// campaigns/robustness_smoke.yaml, a tiny campaigns/robustness.yaml: sweeps through `hbmpc eval`,
// each perturbation reaching the sim, and the report's Robustness section with its rows.
TEST(HbmpcRobustnessSmoke, EachPerturbationReachesTheSimAndTheReportComparesIt) {
  const fs::path out = Root() / "robustness_smoke";
  fs::create_directories(Root());
  const std::string line = testing::BinPath("hbmpc") +
                           " eval " HBMPC_SOURCE_DIR "/campaigns/robustness_smoke.yaml --out " +
                           out.string() + " --quiet";
  ASSERT_EQ(Shell(line, Root() / "robustness_smoke.log"), 0)
      << Slurp(Root() / "robustness_smoke.log");
  const fs::path runs = out / "runs";
  // The plant the sim ran, as it reported it.
  EXPECT_TRUE(ReadJson(runs / "stand-seed0/summary.json")["plant"].is_null());
  const nlohmann::json slippery = ReadJson(runs / "stand-friction0.5-seed0/summary.json")["plant"];
  EXPECT_EQ(slippery["friction"], 0.5) << slippery;
  EXPECT_TRUE(slippery["payload"].is_null()) << slippery;
  const nlohmann::json heavy = ReadJson(runs / "stand-payload10-seed0/summary.json")["plant"];
  EXPECT_EQ(heavy["payload"]["mass"], 10.0) << heavy;
  EXPECT_EQ(heavy["payload"]["body"], "torso_link") << heavy;
  EXPECT_TRUE(heavy["friction"].is_null()) << heavy;
  // The plan delay: the sim held the first plan back 8 steps, and every plan 16 ms longer.
  const nlohmann::json nominal = ReadJson(runs / "stand-seed0/sim_summary.json");
  const nlohmann::json delayed = ReadJson(runs / "stand-plan_delay8-seed0/sim_summary.json");
  EXPECT_EQ(nominal["fallback_steps"], 0);
  EXPECT_EQ(delayed["fallback_steps"], 8);
  EXPECT_NEAR(delayed["plan_age_ms_max"].get<double>() - nominal["plan_age_ms_max"].get<double>(),
              16.0, 1e-6);

  // The push reached the sim and the task manager counted it; the nominal run had none.
  const nlohmann::json pushed = ReadJson(runs / "stand-push40-seed0/summary.json")["disturbances"];
  EXPECT_EQ(pushed["applied"], 1) << pushed;
  EXPECT_EQ(pushed["pushes"], 1) << pushed;
  EXPECT_NEAR(pushed["largest_impulse"].get<double>(), 40.0, 1e-9) << pushed;
  EXPECT_EQ(ReadJson(runs / "stand-seed0/summary.json")["disturbances"]["applied"], 0);

  const std::string report = Slurp(out / "report.md");
  EXPECT_NE(report.find("5 of 5 runs done."), std::string::npos) << report;
  const size_t section = report.find("## Robustness");
  ASSERT_NE(section, std::string::npos) << report;
  size_t at = section;
  // Each table in file order, its magnitudes ascending, one Stand run each, none fallen.
  for (const auto& [heading, rows] : std::vector<std::pair<std::string, std::vector<std::string>>>{
           {"### friction (`plant.friction`)",
            {"| stand | 0.5 | 1 | 0 | 0.00 | – |", "| stand | 1.0 | 1 | 0 | 0.00 | – |"}},
           {"### payload (`plant.payload.mass`)",
            {"| stand | 0 | 1 | 0 | 0.00 | – |", "| stand | 10 | 1 | 0 | 0.00 | – |"}},
           {"### plan_delay (`plan_delay_steps`)",
            {"| stand | 0 | 1 | 0 | 0.00 | – |", "| stand | 8 | 1 | 0 | 0.00 | – |"}},
           {"### push (`random_pushes.impulse`)",
            {"| stand | 0 | 1 | 0 | 0.00 | – |", "| stand | 40 | 1 | 0 | 0.00 | – |"}}}) {
    at = report.find(heading, at);
    ASSERT_NE(at, std::string::npos) << heading << "\n" << report;
    for (const std::string& row : rows) {
      at = report.find(row, at);
      ASSERT_NE(at, std::string::npos) << heading << ": " << row << "\n" << report;
    }
  }
  EXPECT_LT(at, report.find("## Table 2"));
  const nlohmann::json data = ReadJson(out / "report_data.json");
  ASSERT_EQ(data["robustness"].size(), 4u);
  EXPECT_EQ(data["robustness"][0]["lines"][0]["points"][0]["magnitude"], 0.5);
  // The nominal run's score is the 1.0 row's, the same run standing at every sweep's nominal.
  EXPECT_EQ(data["robustness"][0]["lines"][0]["points"][1]["median_score"],
            ReadJson(runs / "stand-seed0/summary.json")["score"]);
  EXPECT_EQ(data["robustness"][1]["lines"][0]["points"][0]["median_score"],
            ReadJson(runs / "stand-seed0/summary.json")["score"]);
}

}  // namespace
}  // namespace hbmpc
