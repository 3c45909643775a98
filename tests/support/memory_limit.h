#pragma once
// Caps this process's address space, so that a decode that tries to allocate gigabytes fails with
// std::bad_alloc instead of exhausting the machine.

#include <cstddef>

namespace hbmpc::wire::testing {

// Sets RLIMIT_AS to the current virtual size plus `headroom_bytes` (never raises the limit).
// Returns false if the limit could not be set.
bool LimitAddressSpace(size_t headroom_bytes);

}  // namespace hbmpc::wire::testing
