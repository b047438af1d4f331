// The height-field occlusion test against Embree's grid geometry, ray by ray, on the same
// float-frame rays: they must agree except where the ray grazes the surface (|clearance| < 1 mm).
#include "vantage/scene/height_field_occluder.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>

#include "vantage/core/rng.hpp"
#include "vantage/geometry/procedural.hpp"
#include "vantage/scene/scene.hpp"

using namespace vantage;

namespace {

constexpr double kGrazingM = 1e-3;

geometry::HeightField field_of(int nx, int ny, double dx, double x0, double y0) {
  geometry::HeightField f;
  f.nx = nx, f.ny = ny, f.dx = f.dy = dx, f.x0 = x0, f.y0 = y0;
  f.z.assign(static_cast<std::size_t>(nx) * ny, 0.0f);
  return f;
}

// White-noise heights (±40 m from one cell to the next) with spikes and a nodata hole: the
// sharpest relief a DEM can have.
geometry::HeightField sharp_field(std::uint64_t seed) {
  auto f = field_of(97, 81, 2.0, 431000.0, 5200000.0);
  Rng rng(seed);
  for (auto& z : f.z) z = static_cast<float>(1200.0 + rng.uniform(-40.0, 40.0));
  for (int k = 0; k < 20; ++k) f.z[static_cast<std::size_t>(rng.uniform(0, 1) * f.z.size())] = 1400.0f;
  for (int j = 30; j < 34; ++j)
    for (int i = 60; i < 66; ++i) f.z[static_cast<std::size_t>(j) * f.nx + i] = NAN;
  return f;
}

// The sample mountains (geometry::make_mountains, as `vantage mesh` writes meshes/) read back
// as the height grid they are.
geometry::HeightField mountains_field() {
  geometry::MountainParams mp;
  mp.triangles = 40'000;
  const auto m = geometry::make_mountains(mp);
  int nx = 1;
  while (nx < static_cast<int>(m.vertices.size()) && m.vertices[nx].y() == m.vertices[0].y()) ++nx;
  const int ny = static_cast<int>(m.vertices.size()) / nx;
  auto f = field_of(nx, ny, m.vertices[1].x() - m.vertices[0].x(), m.vertices[0].x(), m.vertices[0].y());
  for (std::size_t k = 0; k < m.vertices.size(); ++k) f.z[k] = static_cast<float>(m.vertices[k].z());
  return f;
}

struct Tally {
  int rays = 0, occluded = 0, differ = 0, differ_not_grazing = 0;
};

// One packet with every lane on, through Embree (not robust) and through the height field.
struct BothWays {
  scene::RayPacket16 embree, walk;
};
BothWays trace_both(const scene::Scene& s, const scene::RayPacket16& p) {
  scene::PacketMask16 mask;
  for (int k = 0; k < 16; ++k) mask.valid[k] = -1;
  BothWays b{p, p};
  s.occluded16(mask, b.embree, false);
  s.height_field_occluder()->occluded16(mask, b.walk);
  return b;
}

// Traces one packet both ways and tallies the lanes.
void compare_packet(const scene::Scene& s, const scene::RayPacket16& p, Tally& t) {
  const scene::HeightFieldOccluder* hf = s.height_field_occluder();
  const BothWays both = trace_both(s, p);
  const scene::RayPacket16 &a = both.embree, &b = both.walk;
  for (int k = 0; k < 16; ++k) {
    const bool ea = a.tfar[k] == -std::numeric_limits<float>::infinity();
    const bool eb = b.tfar[k] == -std::numeric_limits<float>::infinity();
    ++t.rays;
    t.occluded += ea;
    if (ea == eb) continue;
    ++t.differ;
    const double c = hf->min_clearance(Vec3(p.org_x[k], p.org_y[k], p.org_z[k]), Vec3(p.dir_x[k], p.dir_y[k], p.dir_z[k]),
                                       p.tnear[k], p.tfar[k]);
    if (!(std::abs(c) < kGrazingM)) {
      ++t.differ_not_grazing;
      ADD_FAILURE() << "lane " << k << " embree " << ea << " height field " << eb << " clearance " << c;
    }
  }
}

void set_lane(scene::RayPacket16& p, int k, const Vec3& from, const Vec3& to) {
  p.org_x[k] = static_cast<float>(from.x()), p.org_y[k] = static_cast<float>(from.y()), p.org_z[k] = static_cast<float>(from.z());
  p.dir_x[k] = static_cast<float>(to.x()) - p.org_x[k];
  p.dir_y[k] = static_cast<float>(to.y()) - p.org_y[k];
  p.dir_z[k] = static_cast<float>(to.z()) - p.org_z[k];
  p.tnear[k] = 0.0f, p.tfar[k] = 1.0f, p.time[k] = 0.0f, p.mask[k] = 0xFFFFFFFFu, p.id[k] = static_cast<std::uint32_t>(k);
  p.flags[k] = 0;
}

// Random segments in the float frame: from just above the surface at a random point up to a
// random point in the air (the audit's rays), and between two random points of the scene's box
// (some under the surface, some axis-parallel or vertical).
Tally random_segments(const geometry::HeightField& f, std::uint64_t seed, int packets) {
  scene::Scene s;
  s.add_height_field(f);
  s.commit();
  EXPECT_NE(s.height_field_occluder(), nullptr);
  if (!s.height_field_occluder()) return {};
  const Vec3 o = s.origin();
  const Aabb3 b = s.bounds();
  Rng rng(seed);
  Tally t;
  for (int n = 0; n < packets; ++n) {
    scene::RayPacket16 p;
    for (int k = 0; k < 16; ++k) {
      const double x = rng.uniform(b.min.x() - 5, b.max.x() + 5), y = rng.uniform(b.min.y() - 5, b.max.y() + 5);
      Vec3 from(x, y, rng.uniform(b.min.z() - 10, b.max.z() + 10));
      if (n % 2 == 0) {
        const auto top = s.top_surface(x, y);
        if (top) from.z() = top->position.z() + 0.01;
      }
      Vec3 to(rng.uniform(b.min.x(), b.max.x()), rng.uniform(b.min.y(), b.max.y()), rng.uniform(b.min.z(), b.max.z() + 60));
      if (k == 13) to.x() = from.x();  // axis-parallel in y
      if (k == 14) to.y() = from.y();  // axis-parallel in x
      if (k == 15) to.x() = from.x(), to.y() = from.y();  // vertical
      set_lane(p, k, from - o, to - o);
    }
    compare_packet(s, p, t);
  }
  return t;
}

// Segments that start exactly over a vertex or a cell edge, 1 cm above the surface, and run
// along a grid line, through cell corners on a diagonal, or off at a random angle, up into the
// air or down into the ground: where the walk must step from cell to cell without losing or
// repeating one (a relocation at a corner once sent it back and forth between two cells for
// ever). Embree is no reference here: without its robust mode it may miss a crossing that lies
// exactly on an edge of its grid. The reference is the exhaustive walk over every cell crossed
// (min_clearance, no pyramid): a segment that starts above the surface meets it exactly when
// its least clearance is <= 0. Embree's misses are counted.
struct GridLineTally {
  int rays = 0, occluded = 0, differ_not_grazing = 0, embree_differs = 0;
};

GridLineTally grid_line_segments(const geometry::HeightField& f, std::uint64_t seed, int packets) {
  scene::Scene s;
  s.add_height_field(f);
  s.commit();
  const scene::HeightFieldOccluder* hf = s.height_field_occluder();
  if (!hf) return {};
  const Vec3 o = s.origin();
  Rng rng(seed);
  GridLineTally t;
  const int dirs[8][2] = {{1, 0}, {-1, 0}, {0, 1}, {0, -1}, {1, 1}, {-1, -1}, {1, -1}, {-1, 1}};
  for (int n = 0; n < packets; ++n) {
    scene::RayPacket16 p;
    for (int k = 0; k < 16; ++k) {
      const int i = 1 + static_cast<int>(rng.uniform(0, 1) * (f.nx - 2)), j = 1 + static_cast<int>(rng.uniform(0, 1) * (f.ny - 2));
      const double half = (k % 3 == 1) ? 0.5 : 0.0;  // a third of them start mid-edge
      const double x = f.x0 + (i + half) * f.dx, y = f.y0 + j * f.dy;
      const auto top = s.top_surface(x, y);
      const double z0 = (top ? top->position.z() : 1200.0) + 0.01;
      const int* dv = dirs[(n + k) % 8];
      const double run = (1 + static_cast<int>(rng.uniform(0, 1) * 12)) * f.dx;
      Vec3 to(x + dv[0] * run, y + dv[1] * run, z0 + rng.uniform(-30.0, 120.0));
      if (k == 15) to = Vec3(x + rng.uniform(-20, 20), y + rng.uniform(-20, 20), z0 + 80.0);
      set_lane(p, k, Vec3(x, y, z0) - o, to - o);
    }
    const BothWays both = trace_both(s, p);
    const scene::RayPacket16 &e = both.embree, &h = both.walk;
    for (int k = 0; k < 16; ++k) {
      const double c = hf->min_clearance(Vec3(p.org_x[k], p.org_y[k], p.org_z[k]), Vec3(p.dir_x[k], p.dir_y[k], p.dir_z[k]),
                                         p.tnear[k], p.tfar[k]);
      const bool walk = h.tfar[k] == -std::numeric_limits<float>::infinity();
      const bool embree = e.tfar[k] == -std::numeric_limits<float>::infinity();
      ++t.rays;
      t.occluded += walk;
      t.embree_differs += walk != embree;
      if (std::abs(c) < kGrazingM || walk == (c <= 0.0)) continue;
      ++t.differ_not_grazing;
      ADD_FAILURE() << "lane " << k << " walk " << walk << " least clearance " << c;
    }
  }
  return t;
}

}  // namespace

TEST(HeightFieldOccluder, AgreesWithEmbreeOnSharpRelief) {
  const Tally t = random_segments(sharp_field(3), 17, 400);
  EXPECT_EQ(t.rays, 6400);
  EXPECT_EQ(t.differ_not_grazing, 0);
  // Both outcomes are well represented: the comparison is not all-hidden or all-seen.
  EXPECT_GT(t.occluded, 1000);
  EXPECT_LT(t.occluded, 5400);
  EXPECT_LE(t.differ, 2);
}

TEST(HeightFieldOccluder, AgreesWithEmbreeOnTheSampleMountains) {
  const Tally t = random_segments(mountains_field(), 29, 400);
  EXPECT_EQ(t.differ_not_grazing, 0);
  EXPECT_GT(t.occluded, 1000);
  EXPECT_LT(t.occluded, 5400);
  EXPECT_LE(t.differ, 2);
}

TEST(HeightFieldOccluder, ExactOnOneCellWithAKnownSurface) {
  // One cell, north-east corner at 4 m: over (s, u) with s + u > 1 the surface is
  // z = 4 (s + u − 1) (the (i+1, j)–(i, j+1) diagonal, as Embree splits grid cells).
  auto f = field_of(2, 2, 1.0, 0.0, 0.0);
  f.z[3] = 4.0f;
  scene::Scene s;
  s.add_height_field(f);
  s.commit();
  const auto* hf = s.height_field_occluder();
  ASSERT_NE(hf, nullptr);
  const Vec3 o = s.origin();
  // A horizontal segment at z = 1 along s = u crosses z = 4(2s − 1) = 1 at s = 5/8.
  const Vec3 a = Vec3(0.1, 0.1, 1.0) - o, d = Vec3(0.8, 0.8, 0.0);
  EXPECT_TRUE(hf->occluded(a, d, 0.0, 1.0));
  EXPECT_FALSE(hf->occluded(a, d, 0.0, (0.625 - 0.1) / 0.8 - 1e-6));
  EXPECT_TRUE(hf->occluded(a, d, 0.0, (0.625 - 0.1) / 0.8 + 1e-6));
  // Its least clearance is at the far end (s = 0.9): 1 − 4·0.8 = −2.2 m; on the other diagonal
  // split the surface there would be 4·0.9·0.9 = 3.24, not 3.2.
  EXPECT_NEAR(hf->min_clearance(a, d, 0.0, 1.0), -2.2, 1e-6);
  // Margins: a segment descending from 1 m to 0.5 m over the flat south-west half crosses the
  // surface raised by 0.6 m, not the one raised by 0.4 m; its least clearance is 0.5 m.
  const Vec3 lo = Vec3(0.05, 0.1, 1.0) - o, dl = Vec3(0.0, 0.3, -0.5);
  EXPECT_TRUE(hf->occluded(lo, dl, 0.0, 1.0, 0.6));
  EXPECT_FALSE(hf->occluded(lo, dl, 0.0, 1.0, 0.4));
  EXPECT_NEAR(hf->min_clearance(lo, dl, 0.0, 1.0), 0.5, 1e-6);
  // Wholly under the surface: nothing is crossed (Embree's answer too).
  EXPECT_FALSE(hf->occluded(Vec3(0.1, 0.1, -1.0) - o, Vec3(0.8, 0.8, 0.0), 0.0, 1.0));
  // Off the DEM there is no surface.
  EXPECT_FALSE(hf->occluded(Vec3(2.0, 2.0, -10.0) - o, Vec3(1.0, 0.0, 0.0), 0.0, 1.0));
  EXPECT_EQ(hf->min_clearance(Vec3(2.0, 2.0, -10.0) - o, Vec3(1.0, 0.0, 0.0), 0.0, 1.0),
            std::numeric_limits<double>::infinity());
}

TEST(HeightFieldOccluder, OnlyPureDemScenesHaveOne) {
  scene::Scene with_mesh;
  with_mesh.add_height_field(field_of(4, 4, 1.0, 0.0, 0.0));
  geometry::TriangleMesh m;
  m.vertices = {Vec3(0, 0, 1), Vec3(1, 0, 1), Vec3(0, 1, 1)};
  m.triangles = {{0, 1, 2}};
  with_mesh.add_mesh(m);
  with_mesh.commit();
  EXPECT_EQ(with_mesh.height_field_occluder(), nullptr);
  scene::Scene two;
  two.add_height_field(field_of(4, 4, 1.0, 0.0, 0.0));
  two.add_height_field(field_of(4, 4, 1.0, 10.0, 0.0));
  two.commit();
  EXPECT_EQ(two.height_field_occluder(), nullptr);
}

TEST(HeightFieldOccluder, ExactFromVerticesAlongGridLinesAndDiagonals) {
  const GridLineTally t = grid_line_segments(sharp_field(5), 29, 300);
  EXPECT_EQ(t.rays, 4800);
  EXPECT_EQ(t.differ_not_grazing, 0);
  EXPECT_GT(t.occluded, 500);
  EXPECT_LT(t.occluded, 4300);
  std::printf("%d of %d segments meet the surface; Embree (not robust) differs on %d of them\n", t.occluded, t.rays,
              t.embree_differs);
}

namespace {

// Smooth relief whose steepest triangle is known to be gentler than 1 (a 0.3 ramp and two
// 5 m swells: |∇z| <= sqrt(0.614² + 0.393²) = 0.73 analytically, a little more on the facets),
// optionally with a 40 m plateau whose sides are one cell wide (slope 20).
geometry::HeightField smooth_field(bool plateau) {
  auto f = field_of(121, 101, 2.0, 512000.0, 4100000.0);
  const double kPi = 3.14159265358979;
  for (int j = 0; j < f.ny; ++j)
    for (int i = 0; i < f.nx; ++i) {
      const double x = i * f.dx, y = j * f.dy;
      double z = 800.0 + 0.3 * x + 5.0 * std::sin(2 * kPi * x / 100.0) + 5.0 * std::sin(2 * kPi * y / 80.0);
      if (plateau && i >= 70 && i <= 80 && j >= 40 && j <= 55) z += 40.0;
      f.z[static_cast<std::size_t>(j) * f.nx + i] = static_cast<float>(z);
    }
  return f;
}

// Segments from 1 cm above the surface at a random point, in a random direction, rising with a
// slope (vertical over horizontal) drawn from [m_lo, m_hi].
scene::RayPacket16 rising_packet(const scene::Scene& s, Rng& rng, double m_lo, double m_hi) {
  const Aabb3 b = s.bounds();
  const Vec3 o = s.origin();
  scene::RayPacket16 p;
  for (int k = 0; k < 16; ++k) {
    const double x = rng.uniform(b.min.x() + 1, b.max.x() - 1), y = rng.uniform(b.min.y() + 1, b.max.y() - 1);
    const auto top = s.top_surface(x, y);
    const Vec3 from(x, y, (top ? top->position.z() : 0.0) + 0.01);
    const double az = rng.uniform(0.0, 6.283185307), run = rng.uniform(2.0, 90.0), m = rng.uniform(m_lo, m_hi);
    Vec3 to(x + run * std::cos(az), y + run * std::sin(az), from.z() + m * run);
    to.x() = std::clamp(to.x(), b.min.x(), b.max.x()), to.y() = std::clamp(to.y(), b.min.y(), b.max.y());
    set_lane(p, k, from - o, to - o);
  }
  return p;
}

}  // namespace

// Rays steeper than every triangle, starting above the surface, cannot meet it: the walk must
// see that from the slope pyramid in one skip, without stepping a single cell, and say so for
// every one of them (so must Embree).
TEST(HeightFieldOccluder, RaysSteeperThanTheTerrainSkipAtOnce) {
  scene::Scene s;
  s.add_height_field(smooth_field(false));
  s.commit();
  const auto* hf = s.height_field_occluder();
  ASSERT_NE(hf, nullptr);
  Rng rng(41);
  int rays = 0;
  for (int n = 0; n < 50; ++n) {
    scene::RayPacket16 p = rising_packet(s, rng, 1.0, 4.0);
    const BothWays both = trace_both(s, p);
    const scene::RayPacket16 &e = both.embree, &h = both.walk;
    for (int k = 0; k < 16; ++k) {
      const auto st = hf->walk_steps(Vec3(p.org_x[k], p.org_y[k], p.org_z[k]), Vec3(p.dir_x[k], p.dir_y[k], p.dir_z[k]),
                                     p.tnear[k], p.tfar[k]);
      ++rays;
      EXPECT_FALSE(st.occluded);
      EXPECT_EQ(st.skips, 1);
      EXPECT_EQ(st.cells, 0);
      EXPECT_NE(h.tfar[k], -std::numeric_limits<float>::infinity());
      EXPECT_NE(e.tfar[k], -std::numeric_limits<float>::infinity());
    }
  }
  EXPECT_EQ(rays, 800);
}

// Where the slope bound does not hold (rays gentler than the terrain, or a plateau's one-cell
// cliffs nearby), the walk must fall back to stepping and still be exact: against the
// exhaustive walk over every cell (no holes here, so a segment that starts above the surface
// meets it exactly when its least clearance is <= 0) and against Embree, for the packet path
// (the quick whole-packet test, then walks) and the walk on its own.
TEST(HeightFieldOccluder, SlopeBoundsStayExactNearCliffsAndForGentleRays) {
  scene::Scene s;
  s.add_height_field(smooth_field(true));
  s.commit();
  const auto* hf = s.height_field_occluder();
  ASSERT_NE(hf, nullptr);
  Rng rng(43);
  int rays = 0, occluded = 0, stepped = 0, at_once = 0, embree_differs = 0;
  for (int n = 0; n < 300; ++n) {
    scene::RayPacket16 p = rising_packet(s, rng, n % 3 == 0 ? -0.5 : 0.05, 3.0);
    const BothWays both = trace_both(s, p);
    const scene::RayPacket16 &e = both.embree, &h = both.walk;
    for (int k = 0; k < 16; ++k) {
      const Vec3 org(p.org_x[k], p.org_y[k], p.org_z[k]), dir(p.dir_x[k], p.dir_y[k], p.dir_z[k]);
      const double c = hf->min_clearance(org, dir, p.tnear[k], p.tfar[k]);
      const auto st = hf->walk_steps(org, dir, p.tnear[k], p.tfar[k]);
      const bool packet = h.tfar[k] == -std::numeric_limits<float>::infinity();
      const bool embree = e.tfar[k] == -std::numeric_limits<float>::infinity();
      ++rays;
      occluded += packet;
      (st.cells == 0 ? at_once : stepped) += 1;
      EXPECT_EQ(packet, st.occluded) << "lane " << k;
      if (std::abs(c) < kGrazingM) continue;
      EXPECT_EQ(packet, c <= 0.0) << "lane " << k << " least clearance " << c;
      embree_differs += packet != embree;
    }
  }
  EXPECT_EQ(rays, 4800);
  EXPECT_EQ(embree_differs, 0);
  EXPECT_GT(occluded, 500);
  EXPECT_LT(occluded, 4300);
  EXPECT_GT(at_once, 500);  // both ways of the walk are exercised
  EXPECT_GT(stepped, 500);
}

// A segment lifted off a valley floor along one flank's normal can start under the other,
// steeper flank (by 1 cm · (k² − 1)/√(1 + k²) for flanks of slope k): the slope bound then
// proves nothing, and the walk must find the crossing just ahead of the start. On gentle
// flanks (k < 1) the same lift starts above both, and a ray steeper than k is clear.
TEST(HeightFieldOccluder, AStartUnderTheSurfaceIsNotTakenForAbove) {
  for (const double k : {2.0, 0.5}) {
    auto f = field_of(41, 21, 1.0, 300000.0, 6000000.0);
    const int ic = 20;  // the valley floor: vertex column 20
    for (int j = 0; j < f.ny; ++j)
      for (int i = 0; i < f.nx; ++i) f.z[static_cast<std::size_t>(j) * f.nx + i] = static_cast<float>(100.0 + k * std::abs(i - ic));
    scene::Scene s;
    s.add_height_field(f);
    s.commit();
    const auto* hf = s.height_field_occluder();
    ASSERT_NE(hf, nullptr);
    const Vec3 o = s.origin();
    const double n = std::sqrt(1.0 + k * k);
    const Vec3 floor(f.x0 + ic, f.y0 + 10.3, 100.0);
    const Vec3 start = floor + 0.01 * Vec3(k / n, 0.0, 1.0 / n);  // the west flank's normal
    scene::RayPacket16 p;
    for (int lane = 0; lane < 16; ++lane) {
      const double sign = lane % 2 == 0 ? 1.0 : -1.0, run = 3.0 + lane;
      set_lane(p, lane, start - o, start + Vec3(sign * run, 0.2 * lane, 1.25 * k * run) - o);
    }
    scene::PacketMask16 mask;
    for (int lane = 0; lane < 16; ++lane) mask.valid[lane] = -1;
    scene::RayPacket16 e = p, h = p;
    s.occluded16(mask, e, false);
    hf->occluded16(mask, h);
    for (int lane = 0; lane < 16; ++lane) {
      const bool expect = k > 1.0;
      EXPECT_EQ(h.tfar[lane] == -std::numeric_limits<float>::infinity(), expect) << "k " << k << " lane " << lane;
      EXPECT_EQ(e.tfar[lane] == -std::numeric_limits<float>::infinity(), expect) << "Embree, k " << k << " lane " << lane;
      EXPECT_EQ(hf->walk_steps(Vec3(p.org_x[lane], p.org_y[lane], p.org_z[lane]), Vec3(p.dir_x[lane], p.dir_y[lane], p.dir_z[lane]),
                               0.0, 1.0)
                    .occluded,
                expect);
    }
  }
}

// A packet with no lane (all of them hit a building first, say) is left as it is, and so is
// the empty box its lanes span: no slope bound is looked up for it (UBSan once caught the cell
// index of an infinite box overflowing).
TEST(HeightFieldOccluder, AnEmptyPacketIsLeftAlone) {
  scene::Scene s;
  s.add_height_field(smooth_field(true));
  s.commit();
  const auto* hf = s.height_field_occluder();
  ASSERT_NE(hf, nullptr);
  Rng rng(3);
  scene::RayPacket16 p = rising_packet(s, rng, 0.1, 0.5), q = p;
  scene::PacketMask16 none;
  for (int k = 0; k < 16; ++k) none.valid[k] = 0;
  hf->occluded16(none, q);
  for (int k = 0; k < 16; ++k) EXPECT_EQ(q.tfar[k], p.tfar[k]);
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_EQ(hf->slope_bound_box(inf, inf, -inf, -inf), std::numeric_limits<float>::infinity());
  EXPECT_LT(hf->slope_bound_box(s.bounds().min.x() + 10 - s.origin().x(), s.bounds().min.y() + 10 - s.origin().y(),
                                s.bounds().min.x() + 20 - s.origin().x(), s.bounds().min.y() + 20 - s.origin().y()),
            1.0f);
}
