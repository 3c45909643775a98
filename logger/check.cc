#include "logger/check.h"

#include <vector>

namespace hbmpc::logger {

std::string UsableProblem(const DecodedLog& log, const std::string& path, bool allow_truncated) {
  if (!log.file.error.empty()) return log.file.error;
  if (log.file.file_bytes == 0) return path + " is empty (0 bytes): not an LCM log";
  if (log.events.empty()) {
    return path + " is not an LCM log: no complete event in " +
           std::to_string(log.file.file_bytes) + " bytes";
  }
  if (log.decoded_count() == 0) {
    return path + " holds no hbmpc message: " + std::to_string(log.events.size()) +
           " events, all of unknown types or undecodable (a log of another type set?)";
  }
  if (!allow_truncated && log.file.truncated_tail_bytes > 0) {
    return path + " is truncated: " + std::to_string(log.file.truncated_tail_bytes) +
           " bytes after its last complete event (event " +
           std::to_string(log.events.back().eventnum) +
           "); pass --allow-truncated to use the events before the cut";
  }
  return "";
}

CheckResult CheckLog(const DecodedLog& log, const std::string& path) {
  CheckResult r;
  std::vector<std::string> problems;
  const std::string unusable = UsableProblem(log, path, /*allow_truncated=*/true);
  if (!unusable.empty()) problems.push_back(unusable);
  if (log.file.truncated_tail_bytes > 0) {
    problems.push_back("truncated: " + std::to_string(log.file.truncated_tail_bytes) +
                       " bytes after the last complete event");
  }
  if (log.file.skipped_bytes > 0 || log.file.bad_headers > 0) {
    problems.push_back("corrupt: " + std::to_string(log.file.skipped_bytes) + " bytes skipped, " +
                       std::to_string(log.file.bad_headers) + " bad event headers");
  }
  if (log.timestamps_backwards > 0) {
    problems.push_back("out of order: " + std::to_string(log.timestamps_backwards) +
                       " events with an earlier timestamp than the one before");
  }
  if (log.eventnum_gaps > 0) {
    problems.push_back("lost on disk: " + std::to_string(log.eventnum_gaps) +
                       " event numbers missing");
  }
  if (log.undecodable_count() > 0) {
    problems.push_back("undecodable: " + std::to_string(log.undecodable_count()) + " events");
  }
  int64_t out_of_order = 0;
  for (const auto& [stream, s] : log.sequences.streams()) out_of_order += s.out_of_order;
  if (log.sequences.total_gaps() > 0) {
    problems.push_back("lost on the bus: " + std::to_string(log.sequences.total_gaps()) +
                       " sequence numbers missing");
  }
  if (out_of_order > 0) {
    problems.push_back(std::to_string(out_of_order) + " messages out of sequence order");
  }
  if (log.metadata() == nullptr && log.decoded_count() > 0) {
    problems.push_back("no run_metadata_t (not recorded by `logger record`?)");
  } else if (!log.events.empty() && log.events.front().type != MessageType::kRunMetadata) {
    problems.push_back("the first event is not the run_metadata_t");
  }

  nlohmann::json undecodable = nlohmann::json::object();
  for (const auto& [channel, u] : log.undecodable) {
    undecodable[channel] = {{"count", u.count}, {"first_reason", u.first_reason}};
  }
  r.details = {{"file_bytes", log.file.file_bytes},
               {"events", log.events.size()},
               {"decoded", log.decoded_count()},
               {"events_per_channel", log.per_channel},
               {"unknown_skipped", log.unknown_count()},
               {"unknown_per_channel", log.unknown},
               {"undecodable", undecodable},
               {"truncated_tail_bytes", log.file.truncated_tail_bytes},
               {"skipped_bytes", log.file.skipped_bytes},
               {"bad_headers", log.file.bad_headers},
               {"timestamps_backwards", log.timestamps_backwards},
               {"eventnum_gaps", log.eventnum_gaps},
               {"sequence_gaps", log.sequences.total_gaps()},
               {"streams", log.sequences.ToJson()}};
  r.ok = problems.empty();
  std::string line = r.ok ? "OK: " : "FAIL: ";
  if (r.ok) {
    line += std::to_string(log.events.size()) + " events, " + std::to_string(log.decoded_count()) +
            " decoded, in order, no gaps";
  } else {
    for (size_t i = 0; i < problems.size(); ++i) line += (i ? "; " : "") + problems[i];
  }
  if (log.unknown_count() > 0) {
    line += " (skipped " + std::to_string(log.unknown_count()) + " events of unknown types on " +
            std::to_string(log.unknown.size()) + " channels)";
  }
  r.verdict = line;
  r.details["verdict"] = r.verdict;
  r.details["ok"] = r.ok;
  return r;
}

}  // namespace hbmpc::logger
