#pragma once
// A bounded hand-off from LCM's handle() thread to the disk writer: Push never blocks (a full
// queue drops the event and counts it), so a slow disk can never stall reception.

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <mutex>
#include <optional>

#include "logger/log_file.h"

namespace hbmpc::logger {

class EventQueue {
 public:
  explicit EventQueue(size_t capacity) : capacity_(capacity) {}

  // False (and the event counted as dropped) when the queue is full.
  bool Push(RawEvent event);
  // Waits up to `timeout` for an event; nullopt on timeout or once closed and empty.
  std::optional<RawEvent> Pop(std::chrono::milliseconds timeout);
  // No more pushes; Pop drains what is left, then returns nullopt.
  void Close();
  bool closed_and_empty();
  int64_t dropped() const;
  size_t high_water() const;

 private:
  const size_t capacity_;
  mutable std::mutex mutex_;
  std::condition_variable ready_;
  std::deque<RawEvent> events_;
  bool closed_ = false;
  int64_t dropped_ = 0;
  size_t high_water_ = 0;
};

}  // namespace hbmpc::logger
