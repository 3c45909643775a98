// logger: records an hbmpc bus into a standard LCM log, and reads such logs back (report, export,
// replay, resim, check). See logger/README.md.

#include <spdlog/spdlog.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <vector>

#include "bus/channels.h"
#include "bus/clock.h"
#include "bus/logging.h"
#include "bus/stop_signal.h"
#include "logger/check.h"
#include "logger/decoded_log.h"
#include "logger/export_csv.h"
#include "logger/recorder.h"
#include "logger/replay.h"
#include "logger/report.h"
#include "logger/resim.h"
#include "logger/run_metadata.h"

namespace {

using namespace hbmpc;

// Loads the log and applies the gate; nullopt (after saying why) when it cannot be used.
std::optional<logger::DecodedLog> LoadUsable(const std::string& path, const bus::Channels& channels,
                                             bool allow_truncated) {
  logger::DecodedLog log = logger::LoadLog(path, channels);
  const std::string problem = logger::UsableProblem(log, path, allow_truncated);
  if (!problem.empty()) {
    spdlog::error("{}", problem);
    return std::nullopt;
  }
  if (log.file.truncated_tail_bytes > 0) {
    spdlog::warn("{}: using the {} events before a cut-off tail of {} bytes", path,
                 log.events.size(), log.file.truncated_tail_bytes);
  }
  if (log.unknown_count() > 0) {
    spdlog::info("skipped {} events of unknown types on {} channels", log.unknown_count(),
                 log.unknown.size());
  }
  return log;
}

std::string IsolatedDefaultUrl() {
  if (std::getenv("HBMPC_PRIVATE_BUS") == nullptr) {
    spdlog::warn("not inside scripts/private-bus: the bus is only kept on this machine by ttl=0");
  }
  return "udpm://239.255.76.67:" + std::to_string(7700 + getpid() % 20000) + "?ttl=0";
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"logger: records an hbmpc bus into an LCM log and reads such logs"};
  app.require_subcommand(1);
  std::string lcm_url;
  bus::Channels channels;
  bus::AddBusFlags(&app, &lcm_url, &channels);
  std::string log_path;
  bool allow_truncated = false;

  auto* record = app.add_subcommand("record", "record every channel of the bus into LOG");
  logger::RecorderConfig rc;
  logger::RunMetadataInput meta;
  std::string config_file, stats_path;
  int64_t seed = -1;
  record->add_option("LOG", log_path, "log file to write")->required();
  record->add_option("--git-commit", meta.git_commit, "git describe --dirty of the build");
  record->add_option("--config-file", config_file, "YAML of the resolved configuration");
  record->add_option("--seed", seed, "the run's seed (recorded in the metadata)");
  record->add_option("--run-id", meta.run_id, "identifies the run");
  record->add_option("--flush-interval", rc.flush_interval_s, "seconds between flushes")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  record->add_option("--stats-json", stats_path, "write the recording's counts here on exit");

  auto* report = app.add_subcommand(
      "report", "recompute the episode summary from LOG (several: one run's files, in order)");
  std::string report_out;
  std::vector<std::string> report_logs;
  report->add_option("LOG", report_logs)->required();
  report->add_option("--out", report_out, "write the JSON here instead of stdout");
  report->add_flag("--allow-truncated", allow_truncated, "use a cut-off log up to its last event");

  auto* export_cmd = app.add_subcommand("export", "write one CSV per channel of LOG");
  std::string export_dir;
  export_cmd->add_option("LOG", log_path)->required();
  export_cmd->add_option("--out", export_dir, "folder for the CSV files")->required();
  export_cmd->add_flag("--allow-truncated", allow_truncated);

  auto* replay = app.add_subcommand("replay", "play LOG onto a bus (an isolated one by default)");
  logger::ReplayOptions ro;
  replay->add_option("LOG", log_path)->required();
  replay->add_option("--speed", ro.speed, "time scale (0: as fast as possible)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  replay->add_flag("--allow-truncated", allow_truncated);

  auto* resim = app.add_subcommand("resim", "re-simulate LOG's episode and compare bit for bit");
  logger::ResimOptions so;
  resim->add_option("LOG", log_path)->required();
  resim->add_option("--sim-log", so.sim_log, "sim_server's output (default: LOG.resim_sim.log)");
  resim->add_option("--timeout", so.timeout_s)->capture_default_str();
  resim->add_flag("--allow-truncated", allow_truncated);

  auto* check = app.add_subcommand("check", "integrity of LOG, with a verdict");
  bool check_json = false;
  check->add_option("LOG", log_path)->required();
  check->add_flag("--json", check_json, "print the details as JSON too");

  CLI11_PARSE(app, argc, argv);
  bus::LogToStderr("logger");
  const bool url_given = app.count("--lcm-url") > 0;

  try {
    if (*record) {
      if (!config_file.empty()) meta.config_yaml = logger::ReadTextFile(config_file);
      if (seed >= 0) meta.seeds = {seed};
      rc.path = log_path;
      rc.lcm_url = lcm_url;
      rc.channels = channels;
      bus::InstallStopSignals();
      logger::Recorder recorder(rc, logger::MakeRunMetadata(meta, bus::WallMicros()));
      spdlog::info("recording {} into {}", lcm_url.empty() ? "the default bus" : lcm_url, log_path);
      recorder.Run([] { return bus::StopRequested(); });
      const logger::RecorderStats stats = recorder.stats();
      spdlog::info("wrote {} events ({} bytes); dropped {}, sequence gaps {}", stats.events_written,
                   stats.bytes_written, stats.dropped, stats.sequences.total_gaps());
      if (!stats_path.empty()) std::ofstream(stats_path) << stats.ToJson().dump(2) << "\n";
      return stats.dropped == 0 && stats.write_errors == 0 ? 0 : 1;
    }
    if (*check) {
      const logger::DecodedLog log = logger::LoadLog(log_path, channels);
      const logger::CheckResult r = logger::CheckLog(log, log_path);
      std::cout << r.verdict << "\n";
      if (check_json) std::cout << r.details.dump(2) << "\n";
      return r.ok ? 0 : 1;
    }
    if (*report) {
      // A logger restarted mid-run leaves its run in several files; each must be usable alone.
      std::vector<logger::DecodedLog> logs;
      for (const std::string& path : report_logs) {
        auto log = LoadUsable(path, channels, allow_truncated);
        if (!log) return 1;
        logs.push_back(std::move(*log));
      }
      const nlohmann::json out = logs.size() == 1 ? logger::ReportFromLog(logs.front())
                                                  : logger::ReportFromLogs(std::move(logs));
      if (report_out.empty()) {
        std::cout << out.dump(2) << std::endl;
      } else {
        std::ofstream(report_out) << out.dump(2) << "\n";
      }
      return 0;
    }
    const auto log = LoadUsable(log_path, channels, allow_truncated);
    if (!log) return 1;
    if (*export_cmd) {
      for (const auto& [file, rows] :
           logger::WriteCsvFiles(logger::ExportTables(*log), export_dir)) {
        std::cout << file << " (" << rows << " rows)\n";
      }
      return 0;
    }
    if (*replay) {
      ro.lcm_url = url_given ? lcm_url : IsolatedDefaultUrl();
      logger::LogFileVerdict verdict;
      const auto events = logger::ReadLogFile(log_path, &verdict);
      bus::InstallStopSignals();
      const logger::ReplayResult r =
          logger::Replay(events, ro, [] { return bus::StopRequested(); });
      spdlog::info("replayed {} events onto {} in {:.3f} s ({} failed)", r.published, ro.lcm_url,
                   r.wall_seconds, r.publish_failed);
      return r.publish_failed == 0 ? 0 : 1;
    }
    if (*resim) {
      so.lcm_url = url_given ? lcm_url : IsolatedDefaultUrl();
      so.channels = channels;
      so.sim_server =
          (std::filesystem::read_symlink("/proc/self/exe").parent_path() / "sim_server").string();
      if (so.sim_log.empty()) so.sim_log = log_path + ".resim_sim.log";
      const logger::ResimResult r = logger::Resim(*log, so);
      std::cout << (r.reproduced ? "REPRODUCED: " : "MISMATCH: ") << r.message << "\n";
      return r.reproduced ? 0 : 1;
    }
  } catch (const logger::ReportError& e) {
    spdlog::error("report: {}", e.what());
    return 1;
  } catch (const std::exception& e) {
    spdlog::error("logger: {}", e.what());
    return 2;
  }
  return 2;
}
