#include "logger/decoded_log.h"

namespace hbmpc::logger {

int64_t DecodedLog::decoded_count() const {
  int64_t n = 0;
  for (const auto& e : events) n += std::holds_alternative<std::monostate>(e.message) ? 0 : 1;
  return n;
}

int64_t DecodedLog::undecodable_count() const {
  int64_t n = 0;
  for (const auto& [channel, u] : undecodable) n += u.count;
  return n;
}

int64_t DecodedLog::unknown_count() const {
  int64_t n = 0;
  for (const auto& [channel, count] : unknown) n += count;
  return n;
}

const hbmpc_msgs::run_metadata_t* DecodedLog::metadata() const {
  for (const auto& e : events) {
    if (const auto* m = std::get_if<hbmpc_msgs::run_metadata_t>(&e.message)) return m;
  }
  return nullptr;
}

DecodedLog DecodeEvents(std::vector<RawEvent> raw, const bus::Channels& channels) {
  DecodedLog log;
  log.events.reserve(raw.size());
  int64_t last_timestamp = INT64_MIN;
  int64_t last_eventnum = -1;
  for (RawEvent& r : raw) {
    DecodedEvent e;
    e.eventnum = r.eventnum;
    e.timestamp = r.timestamp;
    e.channel = std::move(r.channel);
    if (r.timestamp < last_timestamp) ++log.timestamps_backwards;
    last_timestamp = std::max(last_timestamp, r.timestamp);
    if (last_eventnum >= 0 && r.eventnum > last_eventnum + 1) {
      log.eventnum_gaps += r.eventnum - last_eventnum - 1;
    }
    last_eventnum = r.eventnum;
    ++log.per_channel[e.channel];
    const int len = static_cast<int>(r.data.size());
    e.type = IdentifyType(channels, e.channel, r.data.data(), len);
    if (e.type == MessageType::kUnknown) {
      ++log.unknown[e.channel];
    } else {
      wire::WireCheck why;
      e.message = DecodeAs(e.type, r.data.data(), len, &why);
      if (std::holds_alternative<std::monostate>(e.message)) {
        Undecodable& u = log.undecodable[e.channel];
        if (u.count++ == 0) u.first_reason = why.reason + " (" + why.detail + ")";
      } else {
        const SequenceKey key = SequenceOf(e.channel, e.message);
        log.sequences.Add(key.stream, key.seq);
      }
    }
    log.events.push_back(std::move(e));
  }
  return log;
}

DecodedLog LoadLog(const std::string& path, const bus::Channels& channels) {
  LogFileVerdict verdict;
  std::vector<RawEvent> raw = ReadLogFile(path, &verdict);
  DecodedLog log = DecodeEvents(std::move(raw), channels);
  log.file = verdict;
  return log;
}

}  // namespace hbmpc::logger
