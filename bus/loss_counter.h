#pragma once
// Counts the messages of one publisher's stream that never arrived, from their sequence numbers:
// every loss on the way (the network, the kernel's socket buffer, LCM's bounded per-subscription
// queue, which drops silently) shows as a hole in the numbers. A window of the last 64 numbers
// tells a late message (it fills its hole and takes its loss back) from a repeat. (The logger's
// SequenceTracker describes a recorded log instead: there a late message stays a gap, and is out
// of order.)

#include <cstdint>

namespace hbmpc::bus {

class LossCounter {
 public:
  enum class Arrival {
    kNext,     // newer than every one seen (the holes it jumps over count as lost)
    kLate,     // older than the newest, not seen before: one loss fewer
    kRepeat,   // seen before
    kRestart,  // far older than the newest: a restarted publisher, counted afresh
  };

  // Returns how seq relates to those seen so far; lost() is updated.
  Arrival Observe(int64_t seq);

  // Messages missing between the first and the newest seen. A late arrival can still lower it.
  int64_t lost() const { return lost_; }

  static constexpr int64_t kWindow = 64;

 private:
  int64_t newest_ = -1;
  uint64_t seen_ = 0;  // bit i: newest_ - i arrived
  bool started_ = false;
  int64_t lost_ = 0;
};

}  // namespace hbmpc::bus
