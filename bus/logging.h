#pragma once
// Every hbmpc process logs to stderr, tagged with its role, so that stdout stays free for results
// (summaries, JSON reports) that scripts parse.

#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include <string>

namespace hbmpc::bus {

inline void LogToStderr(const std::string& process) {
  auto logger = spdlog::stderr_color_mt(process);
  logger->set_pattern("[%H:%M:%S.%e] [%n] [%^%l%$] %v");
  spdlog::set_default_logger(logger);
}

}  // namespace hbmpc::bus
