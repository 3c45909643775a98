#include "logger/sequence_tracker.h"

#include "bus/loss_counter.h"

namespace hbmpc::logger {
namespace {

// As the receivers' loss counters tell a restarted publisher from a late message.
constexpr int64_t kRestartWindow = bus::LossCounter::kWindow;

}  // namespace

void SequenceTracker::Add(const std::string& stream, int64_t seq) {
  StreamCount& s = streams_[stream];
  ++s.received;
  if (s.first_seq < 0) {
    s.first_seq = s.last_seq = seq;
    s.missed_at_start = seq > 0 ? seq : 0;
    return;
  }
  if (seq == s.last_seq) {
    ++s.repeats;
  } else if (seq < s.last_seq && (seq == 0 || seq <= s.last_seq - kRestartWindow)) {
    ++s.restarts;
    s.last_seq = seq;
  } else if (seq < s.last_seq) {
    ++s.out_of_order;
  } else {
    s.gaps += seq - s.last_seq - 1;
    s.last_seq = seq;
  }
}

int64_t SequenceTracker::total_gaps() const {
  int64_t total = 0;
  for (const auto& [name, s] : streams_) total += s.gaps;
  return total;
}

nlohmann::json SequenceTracker::ToJson() const {
  nlohmann::json out = nlohmann::json::object();
  for (const auto& [name, s] : streams_) {
    out[name] = {{"received", s.received},
                 {"first_seq", s.first_seq},
                 {"last_seq", s.last_seq},
                 {"gaps", s.gaps},
                 {"missed_at_start", s.missed_at_start},
                 {"repeats", s.repeats},
                 {"out_of_order", s.out_of_order},
                 {"restarts", s.restarts}};
  }
  return out;
}

}  // namespace hbmpc::logger
