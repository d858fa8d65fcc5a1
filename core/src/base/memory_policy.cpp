// Process memory policy (memory_policy.h).
#include "fieldcal/base/memory_policy.h"

#include <cstddef>  // defines __GLIBC__ on glibc

#include <sys/resource.h>

#if defined(__GLIBC__)
#include <malloc.h>
#endif

namespace fieldcal {

void keepFreedMemoryForReuse() {
#if defined(__GLIBC__)
  mallopt(M_MMAP_MAX, 0);                // no mmap'd blocks: all from the heap
  mallopt(M_TRIM_THRESHOLD, 1 << 30);    // keep up to 1 GiB of freed heap top
#endif
}

std::uint64_t addressSpaceLimit() {
  struct rlimit limit {};
  if (::getrlimit(RLIMIT_AS, &limit) != 0 || limit.rlim_cur == RLIM_INFINITY) return 0;
  return std::uint64_t(limit.rlim_cur);
}

}  // namespace fieldcal
