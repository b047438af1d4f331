// Malformed GeoTIFFs (written byte by byte here: truncated, absurd sizes, bad offsets) give one
// line naming the file; GDAL opens a user's raster in a child process first (probe_raster).
#include <gtest/gtest.h>

#include <chrono>
#include <cstdint>
#include <cstdio>
#include <algorithm>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "support/cli.hpp"
#include "support/scenes.hpp"
#include "vantage/core/error.hpp"
#include "vantage/io/dem.hpp"

namespace {

struct TiffSpec {
  std::uint32_t width = 16, height = 16;
  std::int64_t strip_offset = -1;     ///< -1: where the data really is
  std::int64_t strip_bytes = -1;      ///< -1: width × height × 4
  std::int64_t ifd_offset = 8;
  std::size_t keep_bytes = SIZE_MAX;  ///< the file cut after this many bytes
};

// A little-endian baseline TIFF of float32 heights (one strip, no compression) with a
// GeoTIFF pixel scale of 10 m and a tie point at (500000, 5000000): a projected, north-up grid.
// Height of cell (col, row) = col + 100 row.
std::string geotiff(const TiffSpec& s) {
  std::string b;
  const auto u16 = [&](std::uint16_t v) { b.append(reinterpret_cast<const char*>(&v), 2); };
  const auto u32 = [&](std::uint32_t v) { b.append(reinterpret_cast<const char*>(&v), 4); };
  const auto f64 = [&](double v) { b.append(reinterpret_cast<const char*>(&v), 8); };
  const std::uint32_t entries = 12, ifd = 8, scale_at = ifd + 2 + entries * 12 + 4, tie_at = scale_at + 24,
                      data_at = tie_at + 48;
  b += "II";
  u16(42);
  u32(static_cast<std::uint32_t>(s.ifd_offset));
  u16(static_cast<std::uint16_t>(entries));
  const auto entry = [&](std::uint16_t tag, std::uint16_t type, std::uint32_t count, std::uint32_t value) {
    u16(tag), u16(type), u32(count);
    if (type == 3 && count == 1) u16(static_cast<std::uint16_t>(value)), u16(0);
    else u32(value);
  };
  const std::uint32_t bytes = s.strip_bytes >= 0 ? static_cast<std::uint32_t>(s.strip_bytes) : s.width * s.height * 4;
  entry(256, 4, 1, s.width);
  entry(257, 4, 1, s.height);
  entry(258, 3, 1, 32);
  entry(259, 3, 1, 1);
  entry(262, 3, 1, 1);
  entry(273, 4, 1, s.strip_offset >= 0 ? static_cast<std::uint32_t>(s.strip_offset) : data_at);
  entry(277, 3, 1, 1);
  entry(278, 4, 1, s.height);
  entry(279, 4, 1, bytes);
  entry(339, 3, 1, 3);  // IEEE float
  entry(33550, 12, 3, scale_at);
  entry(33922, 12, 6, tie_at);
  u32(0);
  f64(10.0), f64(10.0), f64(0.0);
  f64(0.0), f64(0.0), f64(0.0), f64(500000.0), f64(5000000.0), f64(0.0);
  const std::uint32_t cells = std::min<std::uint32_t>(s.width * s.height, 16 * 16);
  for (std::uint32_t k = 0; k < cells; ++k) {
    const float z = static_cast<float>(k % 16 + 100 * (k / 16));
    b.append(reinterpret_cast<const char*>(&z), 4);
  }
  if (s.keep_bytes < b.size()) b.resize(s.keep_bytes);
  return b;
}

std::string write(const std::string& path, const std::string& bytes) {
  std::ofstream(path, std::ios::binary) << bytes;
  return path;
}

}  // namespace

TEST(DemHostile, TheWrittenGeoTiffReadsBack) {
  const std::string dir = vantage::testing::temp_dir("dem_hostile_ok");
  const auto dem = vantage::io::load_dem(write(dir + "/ok.tif", geotiff({})));
  ASSERT_EQ(dem.heights.nx, 16);
  ASSERT_EQ(dem.heights.ny, 16);
  EXPECT_DOUBLE_EQ(dem.grid.west_m, 500000.0);
  EXPECT_DOUBLE_EQ(dem.grid.south_m, 5000000.0 - 160.0);
  // Row 0 of the height field is the south row (the file's last): col + 100 · 15 there.
  EXPECT_FLOAT_EQ(dem.heights.z[3], 3.0f + 1500.0f);
  EXPECT_FLOAT_EQ(dem.heights.z[15 * 16 + 3], 3.0f);
}

TEST(DemHostile, MalformedGeoTiffsGiveOneLineNamingTheFile) {
  vantage::io::quiet_gdal();  // as the CLI: GDAL's own messages come back in our one line
  const std::string dir = vantage::testing::temp_dir("dem_hostile");
  struct Case {
    const char* name;
    TiffSpec spec;
  };
  std::vector<Case> cases;
  TiffSpec t;
  t.keep_bytes = 230 + 300;  // the strip cut after 75 of its 256 heights
  cases.push_back({"truncated", t});
  t = {};
  t.keep_bytes = 100;  // inside the IFD
  cases.push_back({"truncated_ifd", t});
  t = {};
  t.width = t.height = 100000;  // 10^10 cells declared, 1 KB of data
  cases.push_back({"absurd_size", t});
  t = {};
  t.width = 65536, t.height = 1;
  t.strip_bytes = 0x7fffffff;  // a strip larger than the file
  cases.push_back({"absurd_strip", t});
  t = {};
  t.strip_offset = 0xfffffff0;  // data past the end of the file
  cases.push_back({"bad_strip_offset", t});
  t = {};
  t.ifd_offset = 0x7ffffff0;  // the directory past the end of the file
  cases.push_back({"bad_ifd_offset", t});
  for (const auto& c : cases) {
    const std::string path = write(dir + "/" + c.name + ".tif", geotiff(c.spec));
    try {
      (void)vantage::io::load_dem(path);
      ADD_FAILURE() << c.name << " was accepted";
    } catch (const vantage::Error& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find(path), std::string::npos) << c.name << ": " << what;
      EXPECT_EQ(what.find('\n'), std::string::npos) << c.name << ": " << what;
      EXPECT_EQ(e.exit_code(), 2) << c.name;
    }
    // The CLI: exit 2, one line on stderr, nothing under --out.
    const auto r = vantage::testing::run_cli("audit -q --dem " + path + " --waypoints " + std::string(VANTAGE_SOURCE_DIR) +
                                                 "/meshes/city_small.waypoints.csv --out " + dir + "/out",
                                             dir);
    EXPECT_EQ(r.exit_code, 2) << c.name << ": " << r.err;
    EXPECT_EQ(r.err.rfind("vantage: error: ", 0), 0u) << c.name << ": " << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << c.name << ": " << r.err;
    EXPECT_FALSE(std::filesystem::exists(dir + "/out")) << c.name;
  }
}

// The probe passes a real DEM and costs a fork plus one decode: printed for the README.
TEST(DemHostile, ProbePassesTheRainierDem) {
  const std::string path = std::string(VANTAGE_SHARED_DATA) + "/terrain/mt_rainier_90m.tif";
  if (!std::filesystem::exists(path)) GTEST_SKIP() << "shared data absent";
  (void)vantage::io::load_dem(path);  // GDAL's drivers and the file in the page cache
  const auto t0 = std::chrono::steady_clock::now();
  EXPECT_NO_THROW(vantage::io::probe_raster(path));
  const double probe_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  const auto t1 = std::chrono::steady_clock::now();
  const auto dem = vantage::io::load_dem(path);
  const double load_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t1).count();
  EXPECT_GT(dem.heights.nx, 0);
  std::printf("probe_raster %.1f ms, load_dem (probe included) %.1f ms on %s\n", probe_ms, load_ms, path.c_str());
}
