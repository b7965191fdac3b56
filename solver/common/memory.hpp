#pragma once
// How much memory this process may still use: the smallest of the machine's available memory
// (MemAvailable), the address-space and data limits (ulimit -v / -d) and the cgroup limit
// (memory.max minus memory.current). Used to refuse, before anything is allocated or written,
// a scene whose memory estimate cannot fit.
#include <string>

namespace rwmi {

// Bytes; +infinity when nothing limits (no /proc, no limits set).
double available_memory_bytes();
// "12.3 GiB available (MemAvailable)" -- the number and which limit set it.
std::string describe_available_memory();
// The peak resident set size of this process so far (getrusage ru_maxrss) in bytes; what
// `rwmi check`'s memory estimate is compared against (docs/benchmarks.md).
double peak_resident_bytes();

}  // namespace rwmi
