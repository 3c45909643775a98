#pragma once
// Counts heap allocations (malloc, calloc, realloc; operator new and Eigen both end in malloc) made
// while a CountAllocations scope is alive, so tests can assert that a hot path does not allocate.
// Linking this replaces the process's malloc; it forwards to glibc's own.

namespace hbmpc::testing {

class CountAllocations {
 public:
  CountAllocations();
  ~CountAllocations();
  CountAllocations(const CountAllocations&) = delete;
  CountAllocations& operator=(const CountAllocations&) = delete;

  long count() const;
};

}  // namespace hbmpc::testing
