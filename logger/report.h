#pragma once
// `logger report`: the episode summary recomputed from a log alone. The states are fed, in log
// order, to the same task_manager::Episode the task manager ran, under the scoring configuration
// the log itself records (run_metadata_t.config_yaml: the launcher's resolved scenario; the task
// manager's RESET command: seed, episode id, walk speed; its episode statuses: task, protocol,
// reward variant), and written with the task manager's own SummaryToJson. So every field equals
// summary.json except those a log cannot hold (kNotRecomputable), left out of the report: what
// the task manager measured on its wall clock, and the launcher's verdict on the recording itself
// (known only from the logger's exit status, after the log is closed).

#include <array>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "logger/decoded_log.h"

namespace hbmpc::logger {

inline constexpr std::array<std::string_view, 3> kNotRecomputable = {
    "wall_seconds", "realtime_factor", "recording_complete"};

// Thrown when the log lacks what scoring needs (no states, no RESET, no configuration).
struct ReportError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// The summary fields (with the logged scenario's "state_source", which `hbmpc run` adds to
// summary.json), plus "estimation_error" when the log has a state estimator's estimates
// (estimation_error.h), "last_factors" (the last scored reward's factors), "log" (events per
// channel, sequence gaps, unknown and undecodable events) and "not_recomputable".
nlohmann::json ReportFromLog(const DecodedLog& log);

// Several logs of one run in recording order (a logger restarted mid-run writes a new file) as one:
// the events concatenated, the later files' run_metadata_t left out (the first file's describes
// the run; each file opens with one), per-channel counts summed, and the publishers' sequence
// numbers counted afresh across the boundaries, so that what was published while no logger ran
// shows as sequence gaps. file is the first log's verdict with the cut-off tails summed.
DecodedLog ConcatenateLogs(std::vector<DecodedLog> logs);

// ReportFromLog over ConcatenateLogs(logs), with "log" giving per file its events and cut-off tail.
nlohmann::json ReportFromLogs(std::vector<DecodedLog> logs);

}  // namespace hbmpc::logger
