#include "vantage/geometry/procedural.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <sstream>
#include <string>
#include <vector>

#include "vantage/core/error.hpp"
#include "vantage/core/parallel.hpp"
#include "vantage/core/rng.hpp"

namespace vantage::geometry {
namespace {

// ---------------------------------------------------------------------------------------------
// Randomness: vantage::Rng (core/rng.hpp), so that a seed means the same scene everywhere.

/// Independent streams for the parts of a scene, so that adding a draw to one part does not
/// reshuffle the others.
std::uint64_t stream_seed(std::uint64_t seed, std::uint64_t stream) { return mix64(seed ^ mix64(stream + 1)); }

// ---------------------------------------------------------------------------------------------
// Validation helpers: messages name the generator and the field as the struct spells it.

std::string num(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

void require(bool ok, const char* generator, const std::string& what) {
  if (!ok) throw_usage_error(std::string(generator) + ": " + what);
}

void validate_common(const char* generator, double size_x_m, double size_y_m, std::size_t triangles) {
  // Written as !(a <= b) so that NaN fails too.
  for (const auto& [name, v] : {std::pair{"size_x_m", size_x_m}, std::pair{"size_y_m", size_y_m}})
    require(v > 0.0 && v <= kMaxProceduralSize_m, generator,
            std::string(name) + " must be in (0, " + num(kMaxProceduralSize_m) + "] m (got " + num(v) + ")");
  require(triangles >= kMinProceduralTriangles && triangles <= kMaxProceduralTriangles, generator,
          "triangles must be in [" + std::to_string(kMinProceduralTriangles) + ", " + std::to_string(kMaxProceduralTriangles) +
              "] (got " + std::to_string(triangles) + ")");
}

// ---------------------------------------------------------------------------------------------
// Regular grids (plane, ground, terrain).

struct GridSize {
  std::size_t nx = 1;
  std::size_t ny = 1;
};

/// Cells close to square with 2·nx·ny ≈ triangles. The count along the shorter side is rounded
/// first and the longer one fitted to it, so the rounding error is at most 1/(2·n_long) — under
/// 1 % for any accepted target — even for long thin areas.
GridSize grid_size_for(double size_x_m, double size_y_m, std::size_t triangles) {
  const double cells = std::max(1.0, static_cast<double>(triangles) / 2.0);
  const double short_m = std::min(size_x_m, size_y_m);
  const double long_m = std::max(size_x_m, size_y_m);
  const auto n_short = static_cast<std::size_t>(std::max(1.0, std::round(std::sqrt(cells * short_m / long_m))));
  const auto n_long = static_cast<std::size_t>(std::max(1.0, std::round(cells / static_cast<double>(n_short))));
  return size_x_m <= size_y_m ? GridSize{n_short, n_long} : GridSize{n_long, n_short};
}

/// Grid coordinate i of n over [0, size]: i/n is exactly 1 at the far edge, so the far edge is
/// exactly `size` (size·i/n would not always be).
double grid_coord(double size, std::size_t i, std::size_t n) { return size * (static_cast<double>(i) / static_cast<double>(n)); }

/// Appends the up-facing triangles of an (nx+1)·(ny+1) vertex grid whose vertex (i, j) has index
/// base + j·(nx+1) + i. Diagonals alternate in a checkerboard so that terrain shows no
/// directional bias from the triangulation.
void append_grid_triangles(TriangleMesh& mesh, std::uint32_t base, const GridSize& g) {
  const auto row = static_cast<std::uint32_t>(g.nx + 1);
  mesh.triangles.reserve(mesh.triangles.size() + 2 * g.nx * g.ny);
  for (std::uint32_t j = 0; j < g.ny; ++j) {
    for (std::uint32_t i = 0; i < g.nx; ++i) {
      const std::uint32_t v00 = base + j * row + i, v10 = v00 + 1, v01 = v00 + row, v11 = v01 + 1;
      if (((i + j) & 1u) == 0) {
        mesh.triangles.push_back({v00, v10, v11});
        mesh.triangles.push_back({v00, v11, v01});
      } else {
        mesh.triangles.push_back({v00, v10, v01});
        mesh.triangles.push_back({v10, v11, v01});
      }
    }
  }
}

/// Appends a flat grid at z = 0 over [0, size_x_m] × [0, size_y_m].
void append_flat_grid(TriangleMesh& mesh, double size_x_m, double size_y_m, const GridSize& g) {
  const auto base = static_cast<std::uint32_t>(mesh.vertices.size());
  mesh.vertices.reserve(mesh.vertices.size() + (g.nx + 1) * (g.ny + 1));
  for (std::size_t j = 0; j <= g.ny; ++j)
    for (std::size_t i = 0; i <= g.nx; ++i)
      mesh.vertices.emplace_back(grid_coord(size_x_m, i, g.nx), grid_coord(size_y_m, j, g.ny), 0.0);
  append_grid_triangles(mesh, base, g);
}

// ---------------------------------------------------------------------------------------------
// Noise.

/// Eight unit gradients as literals: computing them with sin/cos would tie the scene to libm.
constexpr double kDiag = 0.70710678118654752440;
constexpr std::array<std::array<double, 2>, 8> kGradients{
    {{1.0, 0.0}, {-1.0, 0.0}, {0.0, 1.0}, {0.0, -1.0}, {kDiag, kDiag}, {-kDiag, kDiag}, {kDiag, -kDiag}, {-kDiag, -kDiag}}};
/// 2D gradient noise with unit gradients peaks at ±√2/2; this maps it to about [-1, 1].
constexpr double kNoiseScale = 1.41421356237309504880;

double fade(double t) { return t * t * t * (t * (t * 6.0 - 15.0) + 10.0); }  // Perlin 2002: C2 quintic

/// Perlin-style gradient noise at (x, y) (lattice spacing 1), about [-1, 1], zero at lattice points.
double gradient_noise(double x, double y, std::uint64_t seed) {
  const double fx = std::floor(x), fy = std::floor(y);
  const auto ix = static_cast<std::uint64_t>(static_cast<std::int64_t>(fx));
  const auto iy = static_cast<std::uint64_t>(static_cast<std::int64_t>(fy));
  const double dx = x - fx, dy = y - fy;
  const auto corner = [seed](std::uint64_t cx, std::uint64_t cy, double px, double py) {
    // Odd multipliers (golden ratio, xxHash prime) spread neighbouring lattice points apart
    // before the finaliser.
    const auto& g = kGradients[mix64(seed + cx * 0x9E3779B97F4A7C15ULL + cy * 0xC2B2AE3D27D4EB4FULL) & 7u];
    return g[0] * px + g[1] * py;
  };
  const double n00 = corner(ix, iy, dx, dy);
  const double n10 = corner(ix + 1, iy, dx - 1.0, dy);
  const double n01 = corner(ix, iy + 1, dx, dy - 1.0);
  const double n11 = corner(ix + 1, iy + 1, dx - 1.0, dy - 1.0);
  const double u = fade(dx), v = fade(dy);
  const double a = n00 + u * (n10 - n00);
  const double b = n01 + u * (n11 - n01);
  return kNoiseScale * (a + v * (b - a));
}

/// Per-octave seed and domain offset. The offsets keep the lattices of successive octaves from
/// lining up at the origin (where every octave's noise would be zero at once).
struct Octave {
  std::uint64_t seed = 0;
  double dx = 0.0;
  double dy = 0.0;
};

std::vector<Octave> make_octaves(std::uint64_t seed, int count) {
  Rng rng(seed);
  std::vector<Octave> octaves(static_cast<std::size_t>(count));
  for (auto& o : octaves) {
    o.seed = rng.next_u64();
    o.dx = rng.uniform(0.0, 256.0);
    o.dy = rng.uniform(0.0, 256.0);
  }
  return octaves;
}

/// Slightly off 2 so that octave lattices do not coincide (Musgrave's advice for lacunarity).
constexpr double kLacunarity = 1.9731;
/// Each octave's domain is also rotated by atan2(4, 3) ≈ 53.13° — an irrational number of turns,
/// so octaves never realign — which breaks up the axis-aligned creases that gradient noise's
/// lattice leaves in ridged terrain. A Pythagorean triple makes the rotation exact, without libm.
constexpr double kOctaveCos = 0.6;
constexpr double kOctaveSin = 0.8;

/// Next octave's coordinates: rotated and scaled by the lacunarity.
void next_octave(double& x, double& y) {
  const double rx = kLacunarity * (kOctaveCos * x - kOctaveSin * y);
  y = kLacunarity * (kOctaveSin * x + kOctaveCos * y);
  x = rx;
}

/// Fractional Brownian motion: sum of octaves with amplitude `gain`^i; about [-1, 1].
double fbm(double x, double y, const std::vector<Octave>& octaves, double gain) {
  double sum = 0.0, amplitude = 1.0, norm = 0.0;
  for (const auto& o : octaves) {
    sum += amplitude * gradient_noise(x + o.dx, y + o.dy, o.seed);
    norm += amplitude;
    amplitude *= gain;
    next_octave(x, y);
  }
  return sum / norm;
}

/// Musgrave's ridged multifractal ("Texturing & Modeling", ch. 16): 1 − |noise| makes sharp
/// crests where noise crosses zero; weighting each octave by the previous signal keeps valleys
/// smooth and puts detail on the ridges. Offset 1 and gain 2 are his suggested values.
constexpr double kRidgeOffset = 1.0;
constexpr double kRidgeGain = 2.0;

double ridged_multifractal(double x, double y, const std::vector<Octave>& octaves, double roughness) {
  double sum = 0.0, amplitude = 1.0, weight = 1.0;
  for (const auto& o : octaves) {
    double signal = kRidgeOffset - std::abs(gradient_noise(x + o.dx, y + o.dy, o.seed));
    signal *= signal * weight;
    weight = std::clamp(signal * kRidgeGain, 0.0, 1.0);
    sum += signal * amplitude;
    amplitude *= roughness;
    next_octave(x, y);
  }
  return sum;
}

// ---------------------------------------------------------------------------------------------
// City.

struct Rect {
  double x0, y0, x1, y1;
  double width() const { return x1 - x0; }
  double height() const { return y1 - y0; }
};

/// Footprints thinner than this are left as open ground: they would be slivers, not buildings.
constexpr double kMinFootprint_m = 3.0;
/// Towers go only on footprints at least this wide, so that they read as towers, not needles.
constexpr double kMinTowerSide_m = 12.0;
/// Gabled houses: eaves in the lowest quarter of the height range, and roof rise / half-span
/// between 0.45 and 0.9 (pitches of about 24° to 42°, common for residential roofs).
constexpr double kGableEaveShare = 0.25;
constexpr double kGableRiseMin = 0.45;
constexpr double kGableRiseMax = 0.9;
/// Flat-roofed heights at the outskirts are scaled down to this share of the range.
constexpr double kOutskirtsHeightShare = 0.35;

/// Intervals [start, end) of blocks along one side, with a street before, between and after
/// them; widths are drawn in [block_min, block_max] and stretched to fill `length` exactly.
std::vector<std::pair<double, double>> block_intervals(double length, const CityParams& p, Rng& rng) {
  const double mean = 0.5 * (p.block_min_m + p.block_max_m);
  const auto n = static_cast<std::size_t>(std::max(1.0, std::floor((length - p.street_width_m) / (p.street_width_m + mean))));
  std::vector<double> widths(n);
  double sum = 0.0;
  for (auto& w : widths) sum += (w = rng.uniform(p.block_min_m, p.block_max_m));
  const double scale = (length - static_cast<double>(n + 1) * p.street_width_m) / sum;
  std::vector<std::pair<double, double>> out;
  double at = p.street_width_m;
  for (std::size_t i = 0; i < n; ++i) {
    const double end = i + 1 == n ? length - p.street_width_m : at + widths[i] * scale;
    out.emplace_back(at, end);
    at = end + p.street_width_m;
  }
  return out;
}

/// Splits `r` across its longer side until no side exceeds lot_max_m (depth-first, so the lot
/// order, and with it every later draw, depends only on the seed).
void split_lots(const Rect& r, double lot_max_m, Rng& rng, std::vector<Rect>& out) {
  const double w = r.width(), h = r.height();
  if (std::max(w, h) <= lot_max_m) {
    out.push_back(r);
    return;
  }
  const double f = rng.uniform(0.35, 0.65);
  if (w >= h) {
    const double x = r.x0 + f * w;
    split_lots({r.x0, r.y0, x, r.y1}, lot_max_m, rng, out);
    split_lots({x, r.y0, r.x1, r.y1}, lot_max_m, rng, out);
  } else {
    const double y = r.y0 + f * h;
    split_lots({r.x0, r.y0, r.x1, y}, lot_max_m, rng, out);
    split_lots({r.x0, y, r.x1, r.y1}, lot_max_m, rng, out);
  }
}

enum class BuildingKind { kBox, kGabled, kTower };

struct Building {
  Rect footprint;
  BuildingKind kind = BuildingKind::kBox;
  double wall_height_m = 0.0;
  double roof_rise_m = 0.0;  ///< gabled only: ridge height above the eaves
};

/// Indexed triangle builder for one closed solid, so that its edges are shared by index.
class SolidBuilder {
 public:
  explicit SolidBuilder(TriangleMesh& mesh) : mesh_(mesh) {}
  std::uint32_t vertex(double x, double y, double z) {
    mesh_.vertices.emplace_back(x, y, z);
    return static_cast<std::uint32_t>(mesh_.vertices.size() - 1);
  }
  void triangle(std::uint32_t a, std::uint32_t b, std::uint32_t c) { mesh_.triangles.push_back({a, b, c}); }
  /// Quad a-b-c-d, counter-clockwise seen from outside.
  void quad(std::uint32_t a, std::uint32_t b, std::uint32_t c, std::uint32_t d) {
    triangle(a, b, c);
    triangle(a, c, d);
  }

 private:
  TriangleMesh& mesh_;
};

constexpr std::size_t kBoxTriangles = 10;     // 4 walls + roof
constexpr std::size_t kGabledTriangles = 14;  // 2 eave walls + 2 gable ends (3 each) + 2 slopes
constexpr std::size_t kBottomTriangles = 2;

std::size_t building_triangles(const Building& b, bool bottoms) {
  return (b.kind == BuildingKind::kGabled ? kGabledTriangles : kBoxTriangles) + (bottoms ? kBottomTriangles : 0);
}

void append_building(TriangleMesh& mesh, const Building& b, bool bottoms) {
  SolidBuilder s(mesh);
  const Rect& r = b.footprint;
  // Corners counter-clockwise from above. For a gable, start so that edge 0→1 runs along the
  // longer side: the ridge is parallel to it.
  std::array<std::array<double, 2>, 4> c{{{r.x0, r.y0}, {r.x1, r.y0}, {r.x1, r.y1}, {r.x0, r.y1}}};
  if (b.kind == BuildingKind::kGabled && r.height() > r.width()) std::rotate(c.begin(), c.begin() + 1, c.end());
  const double h = b.wall_height_m;
  std::array<std::uint32_t, 4> bot{}, top{};
  for (int k = 0; k < 4; ++k) bot[k] = s.vertex(c[k][0], c[k][1], 0.0);
  for (int k = 0; k < 4; ++k) top[k] = s.vertex(c[k][0], c[k][1], h);
  if (bottoms) s.quad(bot[0], bot[3], bot[2], bot[1]);
  if (b.kind != BuildingKind::kGabled) {
    for (int k = 0; k < 4; ++k) s.quad(bot[k], bot[(k + 1) % 4], top[(k + 1) % 4], top[k]);
    s.quad(top[0], top[1], top[2], top[3]);
    return;
  }
  // Ridge from the middle of edge 3→0 to the middle of edge 1→2 (the gable ends).
  const double zr = h + b.roof_rise_m;
  const std::uint32_t r0 = s.vertex(0.5 * (c[3][0] + c[0][0]), 0.5 * (c[3][1] + c[0][1]), zr);
  const std::uint32_t r1 = s.vertex(0.5 * (c[1][0] + c[2][0]), 0.5 * (c[1][1] + c[2][1]), zr);
  s.quad(bot[0], bot[1], top[1], top[0]);  // eave wall
  s.quad(bot[2], bot[3], top[3], top[2]);  // eave wall
  s.quad(bot[1], bot[2], top[2], top[1]);  // gable end: rectangle …
  s.triangle(top[1], top[2], r1);          // … and its triangle
  s.quad(bot[3], bot[0], top[0], top[3]);
  s.triangle(top[3], top[0], r0);
  s.quad(top[0], top[1], r1, r0);  // roof slopes
  s.quad(top[2], top[3], r0, r1);
}

std::vector<Building> plan_buildings(const CityParams& p) {
  // Separate streams: layout, lot contents, tower choice.
  Rng layout(stream_seed(p.seed, 1));
  Rng lots_rng(stream_seed(p.seed, 2));
  Rng tower_rng(stream_seed(p.seed, 3));

  const auto xs = block_intervals(p.size_x_m, p, layout);
  const auto ys = block_intervals(p.size_y_m, p, layout);
  std::vector<Rect> lots;
  for (const auto& [y0, y1] : ys)
    for (const auto& [x0, x1] : xs) split_lots({x0, y0, x1, y1}, p.lot_max_m, layout, lots);

  const double cx = 0.5 * p.size_x_m, cy = 0.5 * p.size_y_m;
  const double half_diagonal = std::sqrt(cx * cx + cy * cy);
  std::vector<Building> buildings;
  for (const auto& lot : lots) {
    // Draw everything for a lot before deciding, so each lot consumes the same number of draws.
    const bool empty = lots_rng.uniform01() < p.empty_lot_share;
    std::array<double, 4> setback{};
    for (auto& s : setback) s = p.setback_m * (1.0 + lots_rng.uniform01());
    const double kind_u = lots_rng.uniform01(), height_u = lots_rng.uniform01(), rise_u = lots_rng.uniform01();
    const Rect f{lot.x0 + setback[0], lot.y0 + setback[1], lot.x1 - setback[2], lot.y1 - setback[3]};
    if (empty || f.width() < kMinFootprint_m || f.height() < kMinFootprint_m) continue;

    Building b;
    b.footprint = f;
    const double range = p.max_height_m - p.min_height_m;
    if (kind_u < p.gabled_share) {
      b.kind = BuildingKind::kGabled;
      b.wall_height_m = p.min_height_m + kGableEaveShare * range * height_u;
      b.roof_rise_m = 0.5 * std::min(f.width(), f.height()) * (kGableRiseMin + (kGableRiseMax - kGableRiseMin) * rise_u);
    } else {
      // Downtown: taller towards the centre; u^1.5 (via sqrt, exact in IEEE) skews towards low.
      const double dx = 0.5 * (f.x0 + f.x1) - cx, dy = 0.5 * (f.y0 + f.y1) - cy;
      const double centrality = 1.0 - std::min(1.0, std::sqrt(dx * dx + dy * dy) / half_diagonal);
      const double share = kOutskirtsHeightShare + (1.0 - kOutskirtsHeightShare) * centrality;
      b.wall_height_m = p.min_height_m + range * height_u * std::sqrt(height_u) * share;
    }
    buildings.push_back(b);
  }

  // Towers: a partial Fisher–Yates shuffle over the wide-enough buildings.
  std::vector<std::size_t> candidates;
  for (std::size_t i = 0; i < buildings.size(); ++i)
    if (std::min(buildings[i].footprint.width(), buildings[i].footprint.height()) >= kMinTowerSide_m) candidates.push_back(i);
  const std::size_t towers = std::min(candidates.size(), static_cast<std::size_t>(p.tower_count));
  for (std::size_t t = 0; t < towers; ++t) {
    std::swap(candidates[t], candidates[t + tower_rng.below(candidates.size() - t)]);
    Building& b = buildings[candidates[t]];
    b.kind = BuildingKind::kTower;
    b.wall_height_m = tower_rng.uniform(p.tower_min_height_m, p.tower_max_height_m);
    b.roof_rise_m = 0.0;
  }
  return buildings;
}

}  // namespace

// ---------------------------------------------------------------------------------------------

void CityParams::validate() const {
  constexpr const char* g = "city";
  validate_common(g, size_x_m, size_y_m, triangles);
  require(street_width_m > 0.0, g, "street_width_m must be > 0 (got " + num(street_width_m) + ")");
  require(block_min_m > 0.0 && block_min_m <= block_max_m, g,
          "block_min_m must be > 0 and <= block_max_m (got " + num(block_min_m) + ", " + num(block_max_m) + ")");
  const double smallest = 2.0 * street_width_m + block_min_m;
  require(std::min(size_x_m, size_y_m) >= smallest, g,
          "size must be at least 2·street_width_m + block_min_m = " + num(smallest) + " m on each side (got " + num(size_x_m) +
              " × " + num(size_y_m) + ")");
  require(lot_max_m > 0.0, g, "lot_max_m must be > 0 (got " + num(lot_max_m) + ")");
  require(setback_m >= 0.0, g, "setback_m must be >= 0 (got " + num(setback_m) + ")");
  require(empty_lot_share >= 0.0 && empty_lot_share < 1.0, g,
          "empty_lot_share must be in [0, 1) (got " + num(empty_lot_share) + ")");
  require(min_height_m > 0.0 && min_height_m <= max_height_m, g,
          "min_height_m must be > 0 and <= max_height_m (got " + num(min_height_m) + ", " + num(max_height_m) + ")");
  require(gabled_share >= 0.0 && gabled_share <= 1.0, g, "gabled_share must be in [0, 1] (got " + num(gabled_share) + ")");
  require(tower_count >= 0, g, "tower_count must be >= 0 (got " + std::to_string(tower_count) + ")");
  require(tower_min_height_m > 0.0 && tower_min_height_m <= tower_max_height_m, g,
          "tower_min_height_m must be > 0 and <= tower_max_height_m (got " + num(tower_min_height_m) + ", " +
              num(tower_max_height_m) + ")");
}

void MountainParams::validate() const {
  constexpr const char* g = "mountains";
  validate_common(g, size_x_m, size_y_m, triangles);
  require(relief_m > 0.0 && relief_m <= 20'000.0, g, "relief_m must be in (0, 20000] m (got " + num(relief_m) + ")");
  require(feature_size_m > 0.0, g, "feature_size_m must be > 0 (got " + num(feature_size_m) + ")");
  require(octaves >= 1 && octaves <= 16, g, "octaves must be in [1, 16] (got " + std::to_string(octaves) + ")");
  require(roughness > 0.0 && roughness < 1.0, g, "roughness must be in (0, 1) (got " + num(roughness) + ")");
  require(warp_m >= 0.0 && warp_m <= kMaxProceduralSize_m, g,
          "warp_m must be in [0, " + num(kMaxProceduralSize_m) + "] m (got " + num(warp_m) + ")");
  require(valley_exponent >= 0.2 && valley_exponent <= 5.0, g,
          "valley_exponent must be in [0.2, 5] (got " + num(valley_exponent) + ")");
}

void PlaneParams::validate() const { validate_common("plane", size_x_m, size_y_m, triangles); }

TriangleMesh make_plane(const PlaneParams& params) {
  params.validate();
  TriangleMesh mesh;
  append_flat_grid(mesh, params.size_x_m, params.size_y_m, grid_size_for(params.size_x_m, params.size_y_m, params.triangles));
  return mesh;
}

TriangleMesh make_city(const CityParams& params) {
  params.validate();
  const auto buildings = plan_buildings(params);
  std::size_t building_tris = 0;
  for (const auto& b : buildings) building_tris += building_triangles(b, params.building_bottoms);
  // The ground needs at least one cell (two triangles).
  if (building_tris + 2 > params.triangles)
    throw_usage_error("city: the " + std::to_string(buildings.size()) + " buildings of a " + num(params.size_x_m) + " × " +
                      num(params.size_y_m) + " m city need " + std::to_string(building_tris) + " triangles; ask for at least " +
                      std::to_string(building_tris + 2) + " triangles or a smaller size");

  TriangleMesh mesh;
  const GridSize ground = grid_size_for(params.size_x_m, params.size_y_m, params.triangles - building_tris);
  mesh.vertices.reserve((ground.nx + 1) * (ground.ny + 1) + 10 * buildings.size());
  append_flat_grid(mesh, params.size_x_m, params.size_y_m, ground);
  mesh.triangles.reserve(mesh.triangles.size() + building_tris);
  for (const auto& b : buildings) append_building(mesh, b, params.building_bottoms);
  return mesh;
}

TriangleMesh make_mountains(const MountainParams& params) {
  params.validate();
  const GridSize g = grid_size_for(params.size_x_m, params.size_y_m, params.triangles);
  const double cell_m = std::max(params.size_x_m / static_cast<double>(g.nx), params.size_y_m / static_cast<double>(g.ny));

  // Drop octaves whose wavelength is under two cells: the grid cannot represent them (Nyquist)
  // and they would only add aliasing noise.
  int octave_count = 1;
  for (double wavelength = params.feature_size_m / kLacunarity; octave_count < params.octaves && wavelength >= 2.0 * cell_m;
       wavelength /= kLacunarity)
    ++octave_count;
  const auto ridge_octaves = make_octaves(stream_seed(params.seed, 1), octave_count);
  // The massif (where the ridges stand tall) and the warp need only the coarse shape.
  const auto massif_octaves = make_octaves(stream_seed(params.seed, 2), std::min(3, octave_count));
  const auto warp_x_octaves = make_octaves(stream_seed(params.seed, 3), std::min(2, octave_count));
  const auto warp_y_octaves = make_octaves(stream_seed(params.seed, 4), std::min(2, octave_count));
  // Share of the ridge height kept where the massif is lowest: foothills, not a flat plain.
  constexpr double kFoothillShare = 0.3;
  // The massif also lifts the ground by itself: ridged noise alone leaves thin vein-like crests
  // over flat lowland. 0.8 (in units of the first ridge octave) gave broad mountains with crests
  // on top and a median slope near 35° at the defaults (measured on seeds 1 and 2).
  constexpr double kMassifHeight = 0.8;

  TriangleMesh mesh;
  const std::size_t row = g.nx + 1;
  mesh.vertices.resize(row * (g.ny + 1));
  const double inv_feature = 1.0 / params.feature_size_m;
  const double warp = params.warp_m * inv_feature;
  // Rows are independent and write their own slots: the same result on any number of threads.
  parallel_for(g.ny + 1, 16, [&](std::size_t j0, std::size_t j1) {
    for (std::size_t j = j0; j < j1; ++j) {
      const double y_m = grid_coord(params.size_y_m, j, g.ny);
      for (std::size_t i = 0; i < row; ++i) {
        const double x_m = grid_coord(params.size_x_m, i, g.nx);
        const double u = x_m * inv_feature, v = y_m * inv_feature;
        // The massif is twice as coarse as the ridges: valleys between mountain groups.
        const double massif = std::clamp(0.5 + 0.5 * fbm(0.5 * u, 0.5 * v, massif_octaves, 0.5), 0.0, 1.0);
        const double wu = u + warp * fbm(u, v, warp_x_octaves, 0.5);
        const double wv = v + warp * fbm(u, v, warp_y_octaves, 0.5);
        const double ridge = ridged_multifractal(wu, wv, ridge_octaves, params.roughness);
        const double z = kMassifHeight * massif + ridge * (kFoothillShare + (1.0 - kFoothillShare) * massif);
        mesh.vertices[j * row + i] = Vec3(x_m, y_m, z);
      }
    }
  });

  // Rescale to [0, relief_m]; serial min/max so the result does not depend on the threads.
  double lo = INFINITY, hi = -INFINITY;
  for (const auto& p : mesh.vertices) {
    lo = std::min(lo, p.z());
    hi = std::max(hi, p.z());
  }
  const double span = hi - lo;
  for (auto& p : mesh.vertices) {
    const double t = span > 0.0 ? (p.z() - lo) / span : 0.0;
    p.z() = params.relief_m * std::pow(t, params.valley_exponent);
  }
  append_grid_triangles(mesh, 0, g);
  return mesh;
}

}  // namespace vantage::geometry
