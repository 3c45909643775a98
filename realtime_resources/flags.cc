#include "realtime_resources/flags.h"

#include <spdlog/spdlog.h>

namespace hbmpc::realtime_resources {

void AddFlags(CLI::App* app, Flags* flags) {
  app->add_option("--priority", flags->priority,
                  "none | nice:N (-20..19) | fifo:N (1..99, SCHED_FIFO; refused: nice -10)")
      ->capture_default_str();
  app->add_option("--cpus", flags->cpus, "CPU affinity, e.g. 0,1 or 0-3 (default: inherited)");
  app->add_flag("--lock-memory", flags->lock_memory,
                "mlockall(MCL_CURRENT | MCL_FUTURE); refused: a warning, memory unlocked");
}

Request ParseFlags(const Flags& flags) {
  Request request;
  request.priority = ParsePriority(flags.priority, "--priority");
  if (!flags.cpus.empty()) {
    request.cpus = ParseCpuList(flags.cpus, "--cpus");
    CheckCpusAllowed(request.cpus, AllowedCpus(), "--cpus");
  }
  request.lock_memory = flags.lock_memory;
  return request;
}

Granted ApplyAndWarn(const Request& request) {
  Granted granted = Apply(request);
  for (const std::string& w : granted.warnings) spdlog::warn("{}", w);
  return granted;
}

void LogReport(const std::string& process, const Request& request, const Granted& granted,
               bool threads) {
  nlohmann::json report = ToJson(request, granted);
  if (threads) report.update(ReadThreads());
  spdlog::info("{}: {}{}", process, kReportMarker, report.dump());
}

}  // namespace hbmpc::realtime_resources
