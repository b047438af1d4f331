#pragma once
// How much memory a process holds, from Linux /proc: the one reader the budgets, the isolated
// children's watch and the benchmarks share.
#include <cstddef>
#include <string>

namespace vantage {

/// Size of a process's address space and its resident part, bytes.
struct ProcessMemory {
  std::size_t size_bytes = 0;      ///< virtual size (statm field 1)
  std::size_t resident_bytes = 0;  ///< resident set (statm field 2: anonymous, file and shared pages)
};

/// /proc/<pid>/statm of `pid` ("self" or a number); zeros when unreadable (the process is gone).
/// One read of a small file.
ProcessMemory process_memory(const std::string& pid = "self");

/// Resident memory of this process now, bytes (0 when unreadable). One read of /proc/self/statm.
std::size_t resident_memory_bytes();

/// Peak resident memory of this process since it started or since the last
/// reset_peak_resident_memory(), bytes (VmHWM of /proc/self/status; 0 when absent).
std::size_t peak_resident_memory_bytes();

/// Restarts the peak that peak_resident_memory_bytes() reports at the current resident size
/// (writes 5 to /proc/self/clear_refs).
void reset_peak_resident_memory();

}  // namespace vantage
