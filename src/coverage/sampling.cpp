#include "vantage/coverage/sampling.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "vantage/core/budget.hpp"
#include "vantage/core/error.hpp"

namespace vantage::coverage {
namespace {
// Bytes a target cell costs through an audit: its state and sample index, the sample's SoA
// position, normal, area and result arrays (about 12 doubles), and the heatmap's pixels.
constexpr double kTargetBytesPerCell = 128.0;
}  // namespace

double default_resolution(double area_m2) {
  constexpr double kTargetCells = 250'000.0;
  const double raw = std::sqrt(std::max(area_m2, 1e-6) / kTargetCells);
  const double decade = std::pow(10.0, std::floor(std::log10(raw)));
  for (double m : {1.0, 2.0, 5.0, 10.0})
    if (m * decade >= raw * (1.0 - 1e-9)) return m * decade;
  return 10.0 * decade;
}

namespace {

// The share of each cell of the band that lies inside the area, exactly (the area of polygon ∩
// cell over r²), so that the target's area is the area's own at every resolution and on every
// frame (the DEM's cells or one of --resolution): a cell is clipped to the area, not kept or
// dropped whole by where its centre falls. The signed-area accumulation of anti-aliased polygon
// rasterisers (as in font renderers): each edge adds, per row it crosses, its covered share to
// the cells it passes and the rest to the cell after, and a prefix sum along the row gives the
// winding-weighted area per cell. O(cells + edges + cells the edges cross).
class CellCover {
 public:
  CellCover(const geometry::MultiPolygon& area, const Target& t) : nx_(t.nx), ny_(t.ny) {
    // Cell units: u across the row from the band's west edge, v up from its south edge.
    const double r = t.resolution_m, x0 = t.x0, y0 = t.band_y0();
    for (const auto& poly : area.polygons) {
      ring(poly.outer, +1.0, r, x0, y0);
      for (const auto& h : poly.holes) ring(h, -1.0, r, x0, y0);
    }
    std::sort(adds_.begin(), adds_.end(),
              [](const Add& a, const Add& b) { return a.row != b.row ? a.row < b.row : a.col < b.col; });
  }

  /// Calls visit(i, j, share) for every cell of the band with share > 0, row by row.
  template <class Visit>
  void for_each(Visit&& visit) const {
    std::vector<double> line(static_cast<std::size_t>(nx_) + 2);
    std::size_t k = 0;
    for (int j = 0; j < ny_; ++j) {
      if (k == adds_.size() || adds_[k].row != j) continue;  // no edge crosses this row: nothing inside
      std::fill(line.begin(), line.end(), 0.0);
      for (; k < adds_.size() && adds_[k].row == j; ++k) line[static_cast<std::size_t>(adds_[k].col)] += adds_[k].d;
      double acc = 0.0;
      for (int i = 0; i < nx_; ++i) {
        acc += line[static_cast<std::size_t>(i)];
        // Round-off of the sums leaves ±1e-12 where no area is; overlapping polygons count once.
        const double share = std::min(1.0, acc);
        if (share > kMinShare) visit(i, j, share);
      }
    }
  }

 private:
  // Below this share of a cell (1e-9 of r²), a cell the boundary only grazes holds no target.
  static constexpr double kMinShare = 1e-9;
  struct Add {
    int row, col;
    double d;
  };

  void ring(const geometry::Ring& ring, double sign, double r, double x0, double y0) {
    const std::size_t n = ring.size();
    if (n < 3) return;
    // Outer rings add, holes subtract, whatever way round they were drawn; the accumulation
    // below gives a counter-clockwise ring negative cover, hence the minus.
    const double orientation = geometry::signed_area(ring) > 0 ? 1.0 : -1.0;
    const double m = -sign * orientation;
    for (std::size_t a = 0, b = n - 1; a < n; b = a++)
      edge({(ring[b].x() - x0) / r, (ring[b].y() - y0) / r}, {(ring[a].x() - x0) / r, (ring[a].y() - y0) / r}, m);
  }

  // An edge split where it crosses u = 0 and u = nx, each piece's u then clamped to [0, nx]:
  // what lies west of the band moves onto its west edge, which keeps the winding of every point
  // inside the band (the crossings keep their side and their v).
  void edge(Vec2 p, Vec2 q, double m) {
    // The edge's parameters where it crosses u = 0 and u = nx (at most one each), in order.
    double t_cut[2];
    int cuts = 0;
    for (const double u : {0.0, static_cast<double>(nx_)}) {
      if ((p.x() < u) != (q.x() < u)) {
        const double t = (u - p.x()) / (q.x() - p.x());
        if (t > 0.0 && t < 1.0) t_cut[cuts++] = t;
      }
    }
    if (cuts == 2 && t_cut[0] > t_cut[1]) std::swap(t_cut[0], t_cut[1]);
    double from = 0.0;
    for (int c = 0; c <= cuts; ++c) {
      const double to = c < cuts ? t_cut[c] : 1.0;
      if (!(to > from)) continue;
      Vec2 a = p + from * (q - p), b = p + to * (q - p);
      a.x() = std::clamp(a.x(), 0.0, static_cast<double>(nx_));
      b.x() = std::clamp(b.x(), 0.0, static_cast<double>(nx_));
      line(a, b, m);
      from = to;
    }
  }

  void add(int row, int col, double d) {
    if (d != 0.0) adds_.push_back({row, std::clamp(col, 0, nx_ + 1), d});
  }

  // One segment with 0 <= u <= nx: per row, the exact share it sweeps of each cell.
  void line(Vec2 p0, Vec2 p1, double m) {
    if (p0.y() == p1.y()) return;
    double dir = m;
    if (p0.y() > p1.y()) std::swap(p0, p1), dir = -m;
    const double dxdy = (p1.x() - p0.x()) / (p1.y() - p0.y());
    const int j0 = std::max(0, static_cast<int>(std::floor(p0.y())));
    const int j1 = std::min(ny_, static_cast<int>(std::ceil(p1.y())));
    for (int j = j0; j < j1; ++j) {
      const double ya = std::max(static_cast<double>(j), p0.y()), yb = std::min(static_cast<double>(j + 1), p1.y());
      if (!(yb > ya)) continue;
      const double xa = p0.x() + (ya - p0.y()) * dxdy, xb = p0.x() + (yb - p0.y()) * dxdy;
      const double d = (yb - ya) * dir;
      const double lo = std::min(xa, xb), hi = std::max(xa, xb);
      // After the prefix sum, cell i must hold d · G(i): the mean over the segment's height of
      // the share of cell i right of it, G(i) = mean of clamp(i + 1 − u, 0, 1). Each cell gets
      // the step G(i) − G(i − 1); G is 0 left of the segment and 1 from the cell after it on.
      const int i0 = static_cast<int>(std::floor(lo)), i1 = static_cast<int>(std::floor(hi));
      double prev = 0.0;
      for (int i = i0; i <= i1 + 1; ++i) {
        const double g = right_share(lo, hi, static_cast<double>(i + 1));
        add(j, i, d * (g - prev));
        prev = g;
      }
    }
  }

  // The mean of clamp(e − u, 0, 1) for u running evenly from lo to hi.
  static double right_share(double lo, double hi, double e) {
    if (!(hi > lo)) return std::clamp(e - lo, 0.0, 1.0);
    // 1 where u <= e − 1, e − u on (e − 1, e), 0 from e on.
    double sum = std::clamp(e - 1.0, lo, hi) - lo;
    const double a = std::clamp(e - 1.0, lo, hi), b = std::clamp(e, lo, hi);
    sum += (b - a) * (e - 0.5 * (a + b));
    return sum / (hi - lo);
  }

  int nx_, ny_;
  std::vector<Add> adds_;
};

}  // namespace

RasterPlan plan_raster(const scene::Scene& scene, const SamplingOptions& options) {
  const Aabb3& sb = scene.bounds();
  // Default area: the frame's extent, else the scene's XY bounds. (The bounds of a DEM run
  // from its first to its last cell centre, so as the area of a DEM's own frame they would put
  // the centres of its north row and east column on the boundary, outside.)
  const auto& fr = options.frame;
  RasterPlan plan;
  plan.budget = options.budget;
  plan.area =
      options.area ? *options.area
      : fr ? geometry::rectangle({fr->x0, fr->y0}, {fr->x0 + fr->nx * fr->resolution_m, fr->y0 + fr->ny * fr->resolution_m})
           : geometry::rectangle(sb.min.head<2>(), sb.max.head<2>());
  if (plan.area.empty()) throw_usage_error("the area of interest is empty");
  const double r = options.frame                ? options.frame->resolution_m
                   : options.resolution_m > 0.0 ? options.resolution_m
                                                : default_resolution(plan.area.area());
  if (!(r > 0.0) || !std::isfinite(r)) throw_usage_error("`resolution` must be a positive number of metres");
  const auto [lo, hi] = plan.area.bounds();
  plan.frame.x0 = options.frame ? options.frame->x0 : lo.x();
  plan.frame.y0 = options.frame ? options.frame->y0 : lo.y();
  plan.frame.resolution_m = r;
  plan.nx = options.frame ? options.frame->nx : std::ceil((hi.x() - lo.x()) / r - 1e-9);
  plan.ny = options.frame ? options.frame->ny : std::ceil((hi.y() - lo.y()) / r - 1e-9);
  // Doubles, not integers: huge coordinates over a fine resolution overflow any integer count.
  if (!(plan.nx * plan.ny <= static_cast<double>(options.max_samples)))
    throw_usage_error(fmt::format("`resolution` {:g} m gives {:.3g} cells, more than the limit of {}; use a coarser resolution",
                                  r, plan.nx * plan.ny, options.max_samples));
  plan.frame.nx = std::max(1, static_cast<int>(plan.nx));
  plan.frame.ny = std::max(1, static_cast<int>(plan.ny));
  return plan;
}

Target build_raster_band(const scene::Scene& scene, const RasterPlan& plan, int row0, int rows) {
  Target t;
  t.x0 = plan.frame.x0;
  t.y0 = plan.frame.y0;
  t.resolution_m = plan.frame.resolution_m;
  t.nx = plan.frame.nx;
  t.row0 = std::clamp(row0, 0, plan.frame.ny);
  t.ny = std::clamp(rows, 0, plan.frame.ny - t.row0);
  const std::size_t cells = static_cast<std::size_t>(t.nx) * t.ny;
  t.cell_state.assign(cells, CellState::kOutside);
  t.cell_sample.assign(cells, -1);
  // Cells the area's boundary cuts, with the share of each inside (in cell order); every other
  // cell marked inside is inside whole.
  std::vector<std::pair<std::size_t, float>> partial;
  CellCover(plan.area, t).for_each([&](int i, int j, double share) {
    const std::size_t c = static_cast<std::size_t>(j) * t.nx + i;
    t.cell_state[c] = CellState::kNoSurface;
    if (share < 1.0) partial.emplace_back(c, static_cast<float>(share));
  });

  // Each row's queries start a new packet of 16 (the row padded with copies of its last cell):
  // the scene traces 16 rays at a time, and a band must ask exactly the packets the whole
  // raster asks, or a tie between two triangles could resolve differently.
  // Sized first: growing these by push_back copied them over and over (a 36M-cell raster spent
  // more time in those copies and their page faults than in the surface queries).
  std::size_t queries = 0;
  for (int j = 0; j < t.ny; ++j) {
    std::size_t row = 0;
    for (int i = 0; i < t.nx; ++i) row += t.cell_state[static_cast<std::size_t>(j) * t.nx + i] != CellState::kOutside;
    queries += (row + 15) / 16 * 16;
  }
  plan.budget.check("building the sample raster");
  std::vector<double> cx, cy;
  std::vector<std::int32_t> cell_of;  // -1: padding
  cx.reserve(queries), cy.reserve(queries), cell_of.reserve(queries);
  for (int j = 0; j < t.ny; ++j) {
    if ((j & 63) == 0) plan.budget.check("building the sample raster");
    for (int i = 0; i < t.nx; ++i) {
      const std::size_t c = static_cast<std::size_t>(j) * t.nx + i;
      if (t.cell_state[c] == CellState::kOutside) continue;
      const Vec2 p = t.cell_centre(i, j);
      cx.push_back(p.x());
      cy.push_back(p.y());
      cell_of.push_back(static_cast<std::int32_t>(c));
    }
    while (cx.size() % 16 != 0) {
      cx.push_back(cx.back());
      cy.push_back(cy.back());
      cell_of.push_back(-1);
    }
  }
  const std::size_t n = cx.size();
  std::vector<double> z(n);
  std::vector<float> nx(n), ny(n), nz(n);
  scene.top_surface_many(n, cx.data(), cy.data(), z.data(), nx.data(), ny.data(), nz.data(), plan.budget);
  plan.budget.check("building the sample raster");
  const double cell_area = t.resolution_m * t.resolution_m;
  std::size_t next_partial = 0;
  std::size_t found = 0;
  for (std::size_t k = 0; k < n; ++k) found += cell_of[k] >= 0 && !std::isnan(z[k]);
  for (auto* v : {&t.x, &t.y, &t.z}) v->reserve(found);
  for (auto* v : {&t.nx_, &t.ny_, &t.nz_, &t.area_m2}) v->reserve(found);
  t.cell.reserve(found);
  for (std::size_t k = 0; k < n; ++k) {
    if (cell_of[k] < 0 || std::isnan(z[k])) continue;
    const auto c = static_cast<std::size_t>(cell_of[k]);
    t.cell_state[c] = CellState::kTarget;
    t.cell_sample[c] = static_cast<std::int32_t>(t.x.size());
    t.x.push_back(cx[k]);
    t.y.push_back(cy[k]);
    t.z.push_back(z[k]);
    t.nx_.push_back(nx[k]);
    t.ny_.push_back(ny[k]);
    t.nz_.push_back(nz[k]);
    while (next_partial < partial.size() && partial[next_partial].first < c) ++next_partial;
    const bool cut = next_partial < partial.size() && partial[next_partial].first == c;
    t.area_m2.push_back(static_cast<float>(cut ? partial[next_partial].second * cell_area : cell_area));
    t.cell.push_back(cell_of[k]);
  }
  return t;
}

Target build_raster_target(const scene::Scene& scene, const SamplingOptions& options) {
  const RasterPlan plan = plan_raster(scene, options);
  options.budget.check_memory(
      plan.nx * plan.ny * kTargetBytesPerCell,
      fmt::format("the {:.0f} x {:.0f} sample raster at `resolution` {:g} m", plan.nx, plan.ny, plan.frame.resolution_m));
  Target t = build_raster_band(scene, plan, 0, plan.frame.ny);
  if (t.x.empty()) throw Error(ErrorCategory::kInput, "the area of interest misses the surface: no cell has geometry under it");
  return t;
}

bool raster_target_fits(const scene::Scene& scene, const SamplingOptions& options) {
  SamplingOptions unlimited = options;
  unlimited.max_samples = std::numeric_limits<std::size_t>::max();
  const RasterPlan plan = plan_raster(scene, unlimited);
  // Past the cell limit the raster is refused, not tiled: such a resolution is a slip more often
  // than a survey (--tiled traces it when meant).
  if (!(plan.nx * plan.ny <= static_cast<double>(options.max_samples))) return true;
  try {
    options.budget.check_memory(plan.nx * plan.ny * kTargetBytesPerCell, "the sample raster");
    return true;
  } catch (const Error& e) {
    if (e.category() == ErrorCategory::kInput) return false;  // check_memory's refusal
    throw;
  }
}

SamplingOptions site_sampling(const site::Site& site) {
  SamplingOptions s;
  s.budget = site.budget;
  s.area = site.area;
  if (site.resolution_m) s.resolution_m = *site.resolution_m;
  if (site.grid) s.frame = RasterFrame{site.grid->x0, site.grid->y0, site.grid->cell_m, site.grid->nx, site.grid->ny};
  return s;
}

Target build_site_target(const site::Site& site) { return build_raster_target(site.scene, site_sampling(site)); }

}  // namespace vantage::coverage
