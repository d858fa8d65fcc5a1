// Process memory policy for the tools that fit (fieldcal-cli, the desktop app): freed
// memory is kept for reuse instead of being handed back to the system.
//
// Why: the automatic choice factorises one (N + 4)^2 system per candidate, 40 MB at
// N = 2250. glibc serves blocks above 32 MB with mmap and unmaps them on free, so every
// candidate faulted its matrix in afresh: at N = 2250 the kernel's page faults took 10 s
// of a 24 s choice. With freed blocks kept in the heap the next candidate reuses them
// (measured: system time 10 s -> 0.1 s). The library never calls this itself: it is the
// host's decision.
#pragma once

namespace fieldcal {

// glibc: serve large blocks from the heap and do not trim it on free; elsewhere nothing.
void keepFreedMemoryForReuse();

}  // namespace fieldcal
