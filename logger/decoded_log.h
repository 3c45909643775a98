#pragma once
// A whole log read and decoded: every event identified (channel, then fingerprint), wire-checked,
// decoded, and counted — what `report`, `export`, `resim` and `check` work from.

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "bus/channels.h"
#include "logger/log_file.h"
#include "logger/message_types.h"
#include "logger/sequence_tracker.h"

namespace hbmpc::logger {

struct DecodedEvent {
  int64_t eventnum = 0;
  int64_t timestamp = 0;
  std::string channel;
  MessageType type = MessageType::kUnknown;
  AnyMessage message;  // monostate for unknown or undecodable events
};

struct Undecodable {
  int64_t count = 0;
  std::string first_reason;  // e.g. "count_exceeds_remaining (hbmpc_msgs.plan_t.actions: ...)"
};

struct DecodedLog {
  LogFileVerdict file;
  std::vector<DecodedEvent> events;                // every complete event, in file order
  std::map<std::string, int64_t> per_channel;      // events per channel (all of them)
  std::map<std::string, Undecodable> undecodable;  // known type, failed the wire check
  std::map<std::string, int64_t> unknown;          // not a project type: skipped
  int64_t timestamps_backwards = 0;                // event timestamp lower than the previous one
  int64_t eventnum_gaps = 0;                       // event numbers skipped (events lost on disk)
  SequenceTracker sequences;

  int64_t decoded_count() const;
  int64_t undecodable_count() const;
  int64_t unknown_count() const;
  // The first run_metadata_t of the log, or nullptr.
  const hbmpc_msgs::run_metadata_t* metadata() const;
};

DecodedLog DecodeEvents(std::vector<RawEvent> raw, const bus::Channels& channels);
DecodedLog LoadLog(const std::string& path, const bus::Channels& channels);

}  // namespace hbmpc::logger
