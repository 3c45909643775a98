#include "bus/loss_counter.h"

namespace hbmpc::bus {

LossCounter::Arrival LossCounter::Observe(int64_t seq) {
  if (!started_ || seq <= newest_ - kWindow) {
    const Arrival arrival = started_ ? Arrival::kRestart : Arrival::kNext;
    started_ = true;
    newest_ = seq;
    seen_ = 1;
    return arrival;
  }
  if (seq > newest_) {
    const int64_t ahead = seq - newest_;
    lost_ += ahead - 1;
    seen_ = ahead >= kWindow ? 0 : seen_ << ahead;
    seen_ |= 1;
    newest_ = seq;
    return Arrival::kNext;
  }
  const uint64_t bit = uint64_t{1} << (newest_ - seq);
  if (seen_ & bit) return Arrival::kRepeat;
  seen_ |= bit;
  --lost_;
  return Arrival::kLate;
}

}  // namespace hbmpc::bus
