#pragma once
// Counts what a log is missing from its publishers' sequence numbers (each publisher numbers its
// messages on a channel 0, 1, 2, ...). A repeated number is a deliberate re-send (the lockstep sim
// re-announces a state it still waits on), not a new message; a number lower than one already seen
// is out of order — unless it is a publisher that started again (a process restarted, or the next
// task manager of a soak): numbering from 0 again, or from far below (a window of 64) the last
// number, is a restart, counted apart and numbered afresh.

#include <cstdint>
#include <map>
#include <nlohmann/json.hpp>
#include <string>

namespace hbmpc::logger {

struct StreamCount {
  int64_t received = 0;
  int64_t first_seq = -1;
  int64_t last_seq = -1;
  int64_t gaps = 0;             // numbers skipped between the first and the last seen
  int64_t missed_at_start = 0;  // numbers before the first one seen (a logger started late)
  int64_t repeats = 0;
  int64_t out_of_order = 0;
  int64_t restarts = 0;
};

class SequenceTracker {
 public:
  void Add(const std::string& stream, int64_t seq);
  const std::map<std::string, StreamCount>& streams() const { return streams_; }
  int64_t total_gaps() const;
  nlohmann::json ToJson() const;

 private:
  std::map<std::string, StreamCount> streams_;
};

}  // namespace hbmpc::logger
