#pragma once
// What every process does with a received state: check it, and count and log a rejection.

#include "bus/counters.h"
#include "bus/rate_limited_log.h"
#include "state/state_check.h"

namespace hbmpc::state {

// True if msg passes CheckState; otherwise increments "state_rejected_<reason>" and logs (rate
// limited) why.
inline bool AcceptState(const hbmpc_msgs::robot_state_t& msg, const mjModel* m, int64_t fingerprint,
                        bus::Counters* counters, bus::RateLimitedLog* log) {
  const StateCheck check = CheckState(msg, m, fingerprint);
  if (check.ok()) return true;
  const std::string reason = RejectionName(check.rejection);
  counters->Increment("state_rejected_" + reason);
  log->Warn("state_" + reason, "rejected a state (" + reason + "): " + check.detail);
  return false;
}

}  // namespace hbmpc::state
