#include "vantage/core/process_memory.hpp"

#include <gtest/gtest.h>

#include <cstring>
#include <memory>

using vantage::peak_resident_memory_bytes;
using vantage::process_memory;
using vantage::resident_memory_bytes;

TEST(ProcessMemory, TouchedPagesAreResidentAndRaiseThePeak) {
  const auto before = process_memory();
  ASSERT_GT(before.resident_bytes, 0u);
  EXPECT_GE(before.size_bytes, before.resident_bytes);
  // 64 MiB written page by page: all of it becomes resident.
  constexpr std::size_t kBytes = std::size_t(64) << 20;
  auto block = std::make_unique<unsigned char[]>(kBytes);
  std::memset(block.get(), 1, kBytes);
  const std::size_t now = resident_memory_bytes();
  EXPECT_GE(now, before.resident_bytes + (std::size_t(60) << 20));
  EXPECT_GE(peak_resident_memory_bytes(), now - (std::size_t(1) << 20));  // VmHWM ≥ VmRSS (kB vs pages)
  EXPECT_EQ(block[kBytes - 1], 1);
}

TEST(ProcessMemory, AProcessThatIsGoneHasNone) {
  const auto m = process_memory("999999999");
  EXPECT_EQ(m.size_bytes, 0u);
  EXPECT_EQ(m.resident_bytes, 0u);
}
