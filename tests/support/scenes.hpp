#pragma once
// Scenes built in code, with answers known in closed form.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <system_error>
#include <vector>

#include "vantage/geometry/triangle_mesh.hpp"

namespace vantage::testing {

/// Square plane z = z0 over [x0, x0+size]², `n`×`n` quads, facing up.
inline geometry::TriangleMesh plane_mesh(double x0, double y0, double size, int n = 4, double z0 = 0.0) {
  geometry::TriangleMesh m;
  const double s = size / n;
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const double x = x0 + i * s, y = y0 + j * s;
      m.add_quad({x, y, z0}, {x + s, y, z0}, {x + s, y + s, z0}, {x, y + s, z0});
    }
  return m;
}

/// Closed axis-aligned box with outward faces.
inline void add_box(geometry::TriangleMesh& m, const Vec3& lo, const Vec3& hi) {
  const Vec3 p000(lo.x(), lo.y(), lo.z()), p100(hi.x(), lo.y(), lo.z()), p110(hi.x(), hi.y(), lo.z()),
      p010(lo.x(), hi.y(), lo.z()), p001(lo.x(), lo.y(), hi.z()), p101(hi.x(), lo.y(), hi.z()), p111(hi.x(), hi.y(), hi.z()),
      p011(lo.x(), hi.y(), hi.z());
  m.add_quad(p001, p101, p111, p011);  // top
  m.add_quad(p000, p010, p110, p100);  // bottom
  m.add_quad(p000, p100, p101, p001);  // -y
  m.add_quad(p100, p110, p111, p101);  // +x
  m.add_quad(p110, p010, p011, p111);  // +y
  m.add_quad(p010, p000, p001, p011);  // -x
}

/// Slab test: does the segment p→q pass through the open box (lo, hi)?
inline bool segment_hits_box(const Vec3& p, const Vec3& q, const Vec3& lo, const Vec3& hi) {
  double t0 = 0, t1 = 1;
  const Vec3 d = q - p;
  for (int a = 0; a < 3; ++a) {
    if (std::abs(d[a]) < 1e-15) {
      if (p[a] <= lo[a] || p[a] >= hi[a]) return false;
      continue;
    }
    double ta = (lo[a] - p[a]) / d[a], tb = (hi[a] - p[a]) / d[a];
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
    if (t0 >= t1) return false;
  }
  return true;
}

namespace detail {
// The test process's temp dirs, removed when it exits if every test passed: a run of the suite
// made ~700 of them, and nothing removed them (16 800 and 13 GB in /tmp after a few sessions).
// A failed test's files stay for a look, and VANTAGE_KEEP_TEST_DIRS=1 keeps them all.
struct TempDirs {
  std::vector<std::filesystem::path> dirs;
  ~TempDirs() {
    if (std::getenv("VANTAGE_KEEP_TEST_DIRS") != nullptr) return;
    // UnitTest's instance was made before this one (main), so it is still alive here.
    if (!::testing::UnitTest::GetInstance()->Passed()) return;
    for (const auto& d : dirs) {
      std::error_code ec;
      std::filesystem::remove_all(d, ec);
    }
  }
};
inline TempDirs& temp_dirs() {
  static TempDirs t;
  return t;
}
}  // namespace detail

/// A fresh empty directory under the system temp dir, unique per test process; removed at the
/// process's exit when its tests passed (detail::TempDirs).
inline std::string temp_dir(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() / ("vantage_test_" + name + "_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  detail::temp_dirs().dirs.push_back(dir);
  return dir.string();
}

}  // namespace vantage::testing
