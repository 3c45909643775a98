// hbmpc_eval: what `hbmpc eval` runs (hbmpc hands its arguments over).
//   hbmpc eval CAMPAIGN.yaml --out DIR [--jobs K] [--shard I/N] [--quiet]   run, then report
//   hbmpc eval CAMPAIGN.yaml --out DIR --list [--shard I/N]    print one `hbmpc run` line per run
//   hbmpc eval CAMPAIGN.yaml --out DIR --merge DIR1 DIR2...    one report from several folders
// Exit status: 0 all runs done, 1 some failed or not done, 2 a bad campaign or arguments.

#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "bus/logging.h"
#include "launcher/campaign.h"
#include "launcher/eval.h"
#include "launcher/eval_filmstrips.h"
#include "launcher/eval_report.h"

int main(int argc, char** argv) {
  using namespace hbmpc;
  namespace fs = std::filesystem;
  bus::LogToStderr("hbmpc eval");
  CLI::App app{"hbmpc eval: run an evaluation campaign and report on it"};
  std::string campaign_path, out_dir, shard_text;
  std::vector<std::string> merge_dirs;
  launcher::EvalOptions options;
  bool list = false, quiet = false;
  app.add_option("campaign", campaign_path, "campaign YAML (see campaigns/)")->required();
  app.add_option("--out", out_dir, "output folder (runs/<id>/ and report.md)")->required();
  app.add_option("--jobs", options.jobs, "runs at a time (default: half the cores)")
      ->check(CLI::PositiveNumber);
  app.add_option("--shard", shard_text, "run only shard I of N (1-based), e.g. 2/4");
  app.add_flag("--list", list, "print one self-contained `hbmpc run` command per run and exit");
  app.add_option("--merge", merge_dirs, "build one report from these output folders");
  app.add_flag("--quiet", quiet, "no progress bar");
  CLI11_PARSE(app, argc, argv);

  const fs::path bin_dir = fs::read_symlink("/proc/self/exe").parent_path();
  launcher::Campaign campaign;
  std::vector<launcher::CampaignRun> runs;
  try {
    campaign = launcher::LoadCampaign(campaign_path);
    runs = launcher::ExpandRuns(campaign);
    if (!shard_text.empty()) {
      const auto [index, count] = launcher::ParseShard(shard_text);
      runs = launcher::ShardRuns(runs, index, count);
    }
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    return 2;
  }
  out_dir = fs::absolute(out_dir).lexically_normal().string();
  options.out_dir = out_dir;
  options.hbmpc_path = (bin_dir / "hbmpc").string();
  options.progress = !quiet;

  if (list) {
    for (const auto& run : runs) {
      std::printf("%s\n", launcher::ShellLine(
                              launcher::RunCommand(campaign, run, options.hbmpc_path, out_dir))
                              .c_str());
    }
    return 0;
  }
  if (!merge_dirs.empty()) {
    const int copied = launcher::MergeRuns(runs, merge_dirs, out_dir);
    spdlog::info("merged {} runs from {} folders into {}", copied, merge_dirs.size(), out_dir);
  } else {
    spdlog::info("{}: {} runs, {} at a time, into {}", campaign.name, runs.size(), options.jobs,
                 out_dir);
    const launcher::EvalResult result = launcher::RunCampaign(campaign, runs, options);
    spdlog::info("{} already done, {} ran, {} failed", result.skipped, result.ran, result.failed);
    for (const auto& id : result.failed_ids) {
      spdlog::error("run {} failed; see {}/runs/{}/eval.log", id, out_dir, id);
    }
  }
  const launcher::ReportInput input = launcher::ReadRuns(campaign, runs, out_dir);
  const std::string report = launcher::WriteReport(
      input, out_dir, std::string(HBMPC_SOURCE_DIR) + "/scripts/report/plots.py");
  std::ofstream(report, std::ios::app)
      << launcher::WriteFilmstrips(input, out_dir, (bin_dir / "viewer").string());
  std::printf("report: %s\n", report.c_str());
  for (const auto& s : input.summaries) {
    if (s.is_null()) return 1;
  }
  return 0;
}
