// Process memory policy for the tools that fit (fieldcal-cli, the desktop app): freed
// memory is kept for reuse instead of being handed back to the system; and the one place
// that reads the address-space limit the fit adapts to.
//
// Why: the automatic choice factorises one (N + 4)^2 system per candidate, 40 MB at
// N = 2250. glibc serves blocks above 32 MB with mmap and unmaps them on free, so every
// candidate faulted its matrix in afresh: at N = 2250 the kernel's page faults took 10 s
// of a 24 s choice. With freed blocks kept in the heap the next candidate reuses them
// (measured: system time 10 s -> 0.1 s). The library never calls this itself: it is the
// host's decision.
#pragma once

#include <cstdint>

namespace fieldcal {

// glibc: serve large blocks from the heap and do not trim it on free; elsewhere nothing.
void keepFreedMemoryForReuse();

// The process's address-space limit (`ulimit -v`, RLIMIT_AS) in bytes, or 0 when there is
// none. Under one the fit avoids OpenBLAS (saddle_solver.cpp) and runs on one thread
// (fit_threads.h), and running out of memory names the limit.
std::uint64_t addressSpaceLimit();

}  // namespace fieldcal
