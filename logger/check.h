#pragma once
// `logger check`: a log's integrity with a verdict — readable, ordered, nothing lost on the way
// (event numbers, publishers' sequence numbers), everything decodable; channels of unknown types
// are skipped and counted, not failures. UsableProblem is the gate every other subcommand applies
// before trusting a log.

#include <nlohmann/json.hpp>
#include <string>

#include "logger/decoded_log.h"

namespace hbmpc::logger {

// Why the log cannot be used at all ("" when it can): unreadable, empty, not an LCM log, no
// project messages, or (unless allow_truncated) cut off after its last complete event.
std::string UsableProblem(const DecodedLog& log, const std::string& path, bool allow_truncated);

struct CheckResult {
  bool ok = false;
  std::string verdict;  // one line: "OK: ..." or "FAIL: ..." with every problem found
  nlohmann::json details;
};

CheckResult CheckLog(const DecodedLog& log, const std::string& path);

}  // namespace hbmpc::logger
