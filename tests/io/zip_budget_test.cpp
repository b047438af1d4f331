// The KMZ layer inflates in bounded chunks and stops at the memory budget, whatever size the
// archive declares (a 1 MB zip bomb used to take 2.1 GB).
#include <gtest/gtest.h>

#include <chrono>
#include <string>
#include <utility>
#include <vector>

#include "support/scenes.hpp"
#include "vantage/core/budget.hpp"
#include "vantage/core/error.hpp"
#include "vantage/core/process_memory.hpp"

// The zip layer is private to io/flight_plan (src/io/flight_plan/formats.hpp); declared here.
namespace vantage::io::detail {
std::string read_zip_entry(const std::string& path, const std::string& entry, const Budget& budget);
void write_zip(const std::string& path, const std::vector<std::pair<std::string, std::string>>& entries);
}  // namespace vantage::io::detail

using namespace vantage;

TEST(ZipBudget, BombStopsAtTheBudgetAndSmallEntriesReadBack) {
  const std::string dir = vantage::testing::temp_dir("zip_budget");
  const std::string bomb = dir + "/bomb.kmz";
  {
    // 40 MB of one byte deflates to about 40 KB.
    std::vector<std::pair<std::string, std::string>> entries{{"doc.kml", std::string(40u << 20, ' ')}, {"small.txt", "hello"}};
    io::detail::write_zip(bomb, entries);
  }
  EXPECT_EQ(io::detail::read_zip_entry(bomb, "small.txt", Budget()), "hello");
  const std::size_t resident = resident_memory_bytes();
  const Budget tight(0.0, 0.0, resident + (std::size_t(24) << 20));
  const auto t0 = std::chrono::steady_clock::now();
  try {
    io::detail::read_zip_entry(bomb, "doc.kml", tight);
    ADD_FAILURE() << "the 40 MB entry was read under a 24 MB margin";
  } catch (const Error& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("bomb.kmz: archive entry 'doc.kml' (inflated so far"), std::string::npos) << m;
    EXPECT_NE(m.find("`max_memory` is"), std::string::npos) << m;
  }
  // Stopped at the first check (16 MB of output, counted twice), long before 40 MB.
  EXPECT_LE(resident_memory_bytes(), resident + (std::size_t(40) << 20));
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 20.0);  // hang guard
  EXPECT_EQ(io::detail::read_zip_entry(bomb, "doc.kml", Budget()).size(), std::size_t(40) << 20);
}

TEST(ZipBudget, EntryIsInflatedOnlyToAHundredTimesTheArchive) {
  const std::string dir = vantage::testing::temp_dir("zip_ratio");
  const std::string bomb = dir + "/ratio.kmz";
  // 72 MiB of one byte: an archive of about 70 KB, so its ceiling is the 64 MiB floor.
  io::detail::write_zip(bomb, {{"doc.kml", std::string(std::size_t(72) << 20, ' ')}});
  const std::size_t resident = resident_memory_bytes();
  try {
    io::detail::read_zip_entry(bomb, "doc.kml", Budget());  // no --max-memory: the ratio alone stops it
    ADD_FAILURE() << "a 1000:1 entry was inflated whole";
  } catch (const Error& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("ratio.kmz: archive entry 'doc.kml' inflates past 64"), std::string::npos) << m;
    EXPECT_NE(m.find("100 times the archive's"), std::string::npos) << m;
  }
  // Stopped at the ceiling: the string never held more than 64 MiB (its capacity at most that).
  EXPECT_LE(resident_memory_bytes(), resident + (std::size_t(72) << 20));
}
