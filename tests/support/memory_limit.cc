#include "tests/support/memory_limit.h"

#include <sys/resource.h>
#include <unistd.h>

#include <fstream>

namespace hbmpc::wire::testing {

bool LimitAddressSpace(size_t headroom_bytes) {
  std::ifstream statm("/proc/self/statm");
  size_t virtual_pages = 0;
  if (!(statm >> virtual_pages)) return false;
  const size_t page = static_cast<size_t>(sysconf(_SC_PAGESIZE));
  rlimit limit{};
  if (getrlimit(RLIMIT_AS, &limit) != 0) return false;
  const rlim_t wanted = static_cast<rlim_t>(virtual_pages * page + headroom_bytes);
  if (limit.rlim_cur != RLIM_INFINITY && limit.rlim_cur <= wanted) return true;
  limit.rlim_cur = wanted;
  return setrlimit(RLIMIT_AS, &limit) == 0;
}

}  // namespace hbmpc::wire::testing
