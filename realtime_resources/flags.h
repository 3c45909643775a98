#pragma once
// The realtime processes' flags for realtime_resources.h (--priority, --cpus, --lock-memory), so
// that each main adds, checks and reports them in three lines.

#include <CLI/CLI.hpp>
#include <string>

#include "realtime_resources/realtime_resources.h"

namespace hbmpc::realtime_resources {

struct Flags {
  std::string priority = "none";
  std::string cpus;  // empty: as inherited
  bool lock_memory = false;
};

void AddFlags(CLI::App* app, Flags* flags);

// Throws std::invalid_argument naming the flag: a bad priority, a malformed CPU list, a CPU not in
// this process's allowed set.
Request ParseFlags(const Flags& flags);

// Applies the request to the calling thread (before the process starts other threads, which
// inherit it) and logs each warning.
Granted ApplyAndWarn(const Request& request);

// The start-up report, one line: kReportMarker + ToJson, with ReadThreads when `threads`.
void LogReport(const std::string& process, const Request& request, const Granted& granted,
               bool threads);

}  // namespace hbmpc::realtime_resources
