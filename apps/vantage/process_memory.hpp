#pragma once
// Memory figures of this process for the benchmarks (Linux /proc).
#include <malloc.h>

#include <fstream>
#include <string>

namespace vantage::cli {

/// A size line of /proc/self/status ("VmRSS:", "VmHWM:" …), MB; 0 when absent.
inline double proc_status_mb(const char* key) {
  std::ifstream in("/proc/self/status");
  std::string line;
  const std::string k(key);
  while (std::getline(in, line))
    if (line.compare(0, k.size(), k) == 0) return std::stod(line.substr(k.size() + 1)) / 1024.0;
  return 0.0;
}

/// Gives freed memory back and restarts the VmHWM peak (writing 5 to clear_refs), so that the
/// next peak is that of what runs after it.
inline void reset_peak_rss() {
  malloc_trim(0);
  std::ofstream("/proc/self/clear_refs") << "5";
}

}  // namespace vantage::cli
