// Logger benchmark, one run, one JSON report:
//   realistic — `hbmpc run` of Push (extended protocol) with the scripted planner on the realtime
//               clock, a state every physics step (500 Hz) scored by the task manager, recorded by
//               the logger as every run is: what the logger sustains in use, and whether it lost
//               anything. Push because the scripted planner's robot falls within 1.5 s and Stand
//               ends on a fall; Push does not, so the episode (and the log) is full length;
//   flood     — sim_server on the free clock publishing every physics step as fast as it can (the
//               scripted planner's constant plan), recorded: the ceiling, and the loss there;
//   report, check — `logger report` and `logger check` on the realistic run's log (a long one a
//               task manager scored, so it is reportable), timed as a user runs them.
// Rates are over the log's own timestamps from the first to the last state (the part of the run
// the sim was publishing), counted as the recorder counts bytes (payload + channel).
//
// Run inside a private network namespace (LCM traffic must not leave the machine):
//   scripts/private-bus build/bin/logger_bench [--sim-seconds 60] [--out FILE]

#include <spdlog/spdlog.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>
#include <vector>

#include "bus/clock.h"
#include "bus/logging.h"
#include "logger/log_file.h"
#include "tests/support/process.h"

namespace {

using namespace hbmpc;
namespace fs = std::filesystem;
using testing::BinPath;
using testing::Process;

constexpr char kStateChannel[] = "HBMPC_STATE";

// "60", "0.5": as a user types it.
std::string Num(double v) {
  std::ostringstream out;
  out << v;
  return out.str();
}

double Median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

nlohmann::json ReadJson(const fs::path& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot read " + path.string());
  return nlohmann::json::parse(in);
}

// Events and bytes the log holds between its first and last state, over that span of its own
// timestamps; and the whole file's size and event count.
nlohmann::json LogRates(const fs::path& path) {
  logger::LogFileVerdict verdict;
  const std::vector<logger::RawEvent> events = logger::ReadLogFile(path.string(), &verdict);
  if (!verdict.opened) throw std::runtime_error(verdict.error);
  int64_t first = -1, last = -1;
  for (const auto& e : events) {
    if (e.channel != kStateChannel) continue;
    if (first < 0) first = e.timestamp;
    last = e.timestamp;
  }
  if (first < 0 || last <= first) {
    throw std::runtime_error(path.string() + " holds fewer than two states: nothing to time");
  }
  int64_t in_span = 0, bytes = 0, states = 0;
  for (const auto& e : events) {
    if (e.timestamp < first || e.timestamp > last) continue;
    ++in_span;
    bytes += static_cast<int64_t>(e.data.size() + e.channel.size());
    states += e.channel == kStateChannel;
  }
  const double span_s = 1e-6 * static_cast<double>(last - first);
  return {{"log_events", events.size()},
          {"log_file_bytes", verdict.file_bytes},
          {"log_truncated_tail_bytes", verdict.truncated_tail_bytes},
          {"publishing_span_seconds", span_s},
          {"events_in_span", in_span},
          {"events_per_second", static_cast<double>(in_span) / span_s},
          {"states_per_second", static_cast<double>(states) / span_s},
          {"mb_per_second", 1e-6 * static_cast<double>(bytes) / span_s}};
}

// What the recorder counted (its --stats-json), the loss fields first.
nlohmann::json RecorderCounts(const fs::path& stats_path) {
  const nlohmann::json s = ReadJson(stats_path);
  const auto& streams = s["streams"];
  return {{"events_written", s["events_written"]},
          {"bytes_written", s["bytes_written"]},
          {"dropped", s["dropped"]},
          {"write_errors", s["write_errors"]},
          {"sequence_gaps", s["sequence_gaps"]},
          {"state_sequence_gaps",
           streams.contains(kStateChannel) ? streams[kStateChannel]["gaps"] : nlohmann::json()},
          {"queue_high_water", s["queue_high_water"]},
          {"per_channel", s["per_channel"]}};
}

// The 1-minute load average: the machine is shared, and every rate here depends on it.
double LoadAverage() {
  std::ifstream in("/proc/loadavg");
  double load = -1;
  in >> load;
  return load;
}

bool Lossless(const nlohmann::json& counts) {
  return counts["dropped"] == 0 && counts["write_errors"] == 0 && counts["sequence_gaps"] == 0;
}

// `hbmpc run` as a user starts it, a state and a reward every physics step on the realtime clock.
// (Push: the only task whose episode a fall does not end; see the header.)
nlohmann::json Realistic(double sim_seconds, const fs::path& dir) {
  const fs::path out = dir / "run";
  fs::remove_all(out);
  const std::vector<std::string> sets = {"planner=scripted", "clock=realtime", "protocol=extended",
                                         "physics_steps_per_reward=1",
                                         "episode_seconds=" + Num(sim_seconds)};
  const std::string scenario = std::string(HBMPC_SOURCE_DIR) + "/scenarios/push.yaml";
  std::vector<std::string> argv = {BinPath("hbmpc"), "run",   scenario,
                                   "--quiet",        "--out", out.string()};
  for (const auto& s : sets) argv.insert(argv.end(), {"--set", s});
  spdlog::info("realistic: hbmpc run, {} s of sim time on the realtime clock", sim_seconds);
  const double t0 = bus::MonotonicSeconds();
  Process run(argv, (dir / "hbmpc.log").string());
  const auto status = run.Wait(3 * sim_seconds + 120);
  const double wall = bus::MonotonicSeconds() - t0;
  if (!status || *status != 0) {
    throw std::runtime_error("hbmpc run failed; see " + (dir / "hbmpc.log").string() + " and " +
                             (out / "logs").string());
  }
  const nlohmann::json summary = ReadJson(out / "summary.json");
  std::string command = "hbmpc run scenarios/push.yaml";
  for (const auto& s : sets) command += " --set " + s;
  nlohmann::json r = {{"command", command},
                      {"hbmpc_wall_seconds", wall},
                      {"episode_env_steps", summary["env_steps"]},
                      {"episode_terminated_by", summary["terminated_by"]},
                      {"episode_fell", summary["fell"]},
                      {"task_manager_state_gaps", summary["state_gaps"]},
                      // Below 1 when the task manager could not keep up (a loaded machine).
                      {"task_manager_realtime_factor", summary["realtime_factor"]},
                      {"log", (out / "run.lcmlog").string()}};
  r.update(LogRates(out / "run.lcmlog"));
  r["recorder"] = RecorderCounts(out / "logger_stats.json");
  r["lossless"] = Lossless(r["recorder"]);
  return r;
}

// sim_server flat out, a state every physics step, recorded.
nlohmann::json Flood(double sim_seconds, const fs::path& dir) {
  const std::string url = "udpm://239.255.76.67:" + std::to_string(7900 + getpid() % 90) + "?ttl=0";
  const fs::path log = dir / "flood.lcmlog", stats = dir / "flood_stats.json";
  spdlog::info("flood: sim_server --clock free --publish-every 1 for {} s of sim time",
               sim_seconds);
  Process recorder(
      {BinPath("logger"), "--lcm-url", url, "record", log.string(), "--stats-json", stats.string()},
      (dir / "flood_logger.log").string());
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  Process planner({BinPath("scripted_planner"), "--lcm-url", url, "--mode", "constant"},
                  (dir / "flood_planner.log").string());
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  const fs::path sim_summary = dir / "flood_sim.json";
  const int sim_status =
      Process({BinPath("sim_server"), "--lcm-url", url, "--scene", "stand", "--clock", "free",
               "--publish-every", "1", "--autostart", "--max-sim-seconds", Num(sim_seconds),
               "--summary-json", sim_summary.string()},
              (dir / "flood_sim.log").string())
          .Wait(600)
          .value_or(-1);
  planner.Stop();
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  const int logger_status = recorder.Stop(30);
  if (sim_status != 0) throw std::runtime_error("sim_server failed; see " + dir.string());
  if (!fs::exists(stats)) {
    throw std::runtime_error("the logger wrote no stats; see " + dir.string());
  }
  const nlohmann::json sim = ReadJson(sim_summary);
  nlohmann::json r = {{"sim_physics_steps", sim["physics_steps"]},
                      {"sim_wall_seconds", sim["wall_seconds"]},
                      {"sim_steps_per_second", sim["steps_per_second"]},
                      {"logger_exit_status", logger_status},
                      {"log", log.string()}};
  r.update(LogRates(log));
  r["recorder"] = RecorderCounts(stats);
  r["lossless"] = Lossless(r["recorder"]);
  return r;
}

// Median wall time of `logger <subcommand> LOG ...` over `repeats` runs, and events per second;
// a failure is reported (with the reader's last words) instead of a time.
nlohmann::json TimeReader(const std::string& subcommand, const std::vector<std::string>& extra,
                          const fs::path& log, int64_t events, int repeats, const fs::path& dir) {
  std::vector<double> walls;
  const fs::path output = dir / (subcommand + ".log");
  for (int i = 0; i < repeats; ++i) {
    std::vector<std::string> argv = {BinPath("logger"), subcommand, log.string()};
    argv.insert(argv.end(), extra.begin(), extra.end());
    const double t0 = bus::MonotonicSeconds();
    const auto status = Process(argv, output.string()).Wait(600);
    walls.push_back(bus::MonotonicSeconds() - t0);
    if (!status || *status != 0) {
      std::ifstream in(output);
      std::string line, last;
      while (std::getline(in, line)) last = line;
      spdlog::error("logger {} failed: {}", subcommand, last);
      return {{"ok", false}, {"error", last}, {"output", output.string()}};
    }
  }
  const double wall = Median(walls);
  return {{"ok", true},
          {"events", events},
          {"repeats", repeats},
          {"wall_seconds_median", wall},
          {"wall_seconds_all", walls},
          {"events_per_second", static_cast<double>(events) / wall}};
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"logger_bench: logger throughput without loss, and report/check speed"};
  double sim_seconds = 60;
  // The sim flat out does ~17000 steps/s on 2 cores here: 200 s of sim time is ~12 s of flood.
  double flood_sim_seconds = 200;
  int repeats = 3;
  std::string out;
  std::string tmp = "/tmp/logger_bench";
  app.add_option("--sim-seconds", sim_seconds, "realistic run's sim time (realtime: as much wall)")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.add_option("--flood-sim-seconds", flood_sim_seconds, "flood's sim time")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.add_option("--repeats", repeats, "runs of report and check (median)")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.add_option("--out", out, "write the JSON report here too");
  app.add_option("--tmp", tmp, "folder for the logs and the processes' output")
      ->capture_default_str();
  CLI11_PARSE(app, argc, argv);
  bus::LogToStderr("logger_bench");
  if (std::getenv("HBMPC_PRIVATE_BUS") == nullptr) {
    spdlog::error("run inside scripts/private-bus: scripts/private-bus {} ...", argv[0]);
    return 2;
  }

  try {
    const fs::path dir(tmp);
    fs::create_directories(dir);
    nlohmann::json report = {{"benchmark", "logger"},
                             {"hardware_threads", std::thread::hardware_concurrency()},
                             {"sim_seconds", sim_seconds},
                             {"flood_sim_seconds", flood_sim_seconds}};
    report["load_average_at_start"] = LoadAverage();
    report["realistic"] = Realistic(sim_seconds, dir);
    report["flood"] = Flood(flood_sim_seconds, dir);
    const fs::path log = report["realistic"]["log"].get<std::string>();
    const int64_t events = report["realistic"]["log_events"].get<int64_t>();
    spdlog::info("timing logger report and check on {} ({} events)", log.string(), events);
    report["report"] =
        TimeReader("report", {"--out", (dir / "report.json").string()}, log, events, repeats, dir);
    report["check"] = TimeReader("check", {}, log, events, repeats, dir);
    report["load_average_at_end"] = LoadAverage();
    std::cout << report.dump(2) << std::endl;
    if (!out.empty()) std::ofstream(out) << report.dump(2) << "\n";
    return report["report"]["ok"] == true && report["check"]["ok"] == true ? 0 : 1;
  } catch (const std::exception& e) {
    spdlog::error("logger_bench: {}", e.what());
    return 1;
  }
}
