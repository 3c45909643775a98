#pragma once
// `logger export`: one CSV per channel for plotting — states (time, qpos, qvel, ctrl, sensordata,
// ...), plans (knots and actions), episode statuses (rewards and their factors), planner statuses
// (timings), commands and heartbeats. Every row starts with the log timestamp; doubles are written
// so that they parse back exactly.

#include <map>
#include <string>

#include "logger/csv_table.h"
#include "logger/decoded_log.h"

namespace hbmpc::logger {

// Tables by channel name (unknown and undecodable events are left out).
std::map<std::string, CsvTable> ExportTables(const DecodedLog& log);

// Writes <out_dir>/<channel>.csv for every table; returns the files written.
std::map<std::string, size_t> WriteCsvFiles(const std::map<std::string, CsvTable>& tables,
                                            const std::string& out_dir);

}  // namespace hbmpc::logger
