#include "logger/event_queue.h"

namespace hbmpc::logger {

bool EventQueue::Push(RawEvent event) {
  {
    std::lock_guard lock(mutex_);
    if (closed_ || events_.size() >= capacity_) {
      ++dropped_;
      return false;
    }
    events_.push_back(std::move(event));
    high_water_ = std::max(high_water_, events_.size());
  }
  ready_.notify_one();
  return true;
}

std::optional<RawEvent> EventQueue::Pop(std::chrono::milliseconds timeout) {
  std::unique_lock lock(mutex_);
  ready_.wait_for(lock, timeout, [&] { return !events_.empty() || closed_; });
  if (events_.empty()) return std::nullopt;
  RawEvent e = std::move(events_.front());
  events_.pop_front();
  return e;
}

void EventQueue::Close() {
  {
    std::lock_guard lock(mutex_);
    closed_ = true;
  }
  ready_.notify_all();
}

bool EventQueue::closed_and_empty() {
  std::lock_guard lock(mutex_);
  return closed_ && events_.empty();
}

int64_t EventQueue::dropped() const {
  std::lock_guard lock(mutex_);
  return dropped_;
}

size_t EventQueue::high_water() const {
  std::lock_guard lock(mutex_);
  return high_water_;
}

}  // namespace hbmpc::logger
