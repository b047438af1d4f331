#include "vantage/core/process_memory.hpp"

#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <string>

namespace vantage {

ProcessMemory process_memory(const std::string& pid) {
  std::FILE* f = std::fopen(("/proc/" + pid + "/statm").c_str(), "r");
  if (!f) return {};
  unsigned long size = 0, resident = 0;
  const int n = std::fscanf(f, "%lu %lu", &size, &resident);
  std::fclose(f);
  if (n != 2) return {};
  const auto page = static_cast<std::size_t>(::sysconf(_SC_PAGESIZE));
  return {static_cast<std::size_t>(size) * page, static_cast<std::size_t>(resident) * page};
}

std::size_t resident_memory_bytes() { return process_memory("self").resident_bytes; }

std::size_t peak_resident_memory_bytes() {
  std::ifstream in("/proc/self/status");
  const std::string key = "VmHWM:";
  for (std::string line; std::getline(in, line);)
    if (line.compare(0, key.size(), key) == 0) return static_cast<std::size_t>(std::stoull(line.substr(key.size()))) * 1024;
  return 0;
}

void reset_peak_resident_memory() { std::ofstream("/proc/self/clear_refs") << "5"; }

}  // namespace vantage
