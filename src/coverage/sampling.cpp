#include "vantage/coverage/sampling.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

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

// Scanline fill of the area: per row, the x-crossings of every ring edge, sorted; even-odd
// between them. O(edges · rows + cells) instead of a point-in-polygon test per cell.
void mark_inside(const geometry::MultiPolygon& area, Target& t) {
  std::vector<double> xs;
  for (int j = 0; j < t.ny; ++j) {
    const double y = t.cell_centre(0, j).y();
    xs.clear();
    auto add_ring = [&](const geometry::Ring& ring) {
      const std::size_t n = ring.size();
      for (std::size_t a = 0, b = n - 1; a < n; b = a++) {
        const Vec2& p = ring[a];
        const Vec2& q = ring[b];
        if ((p.y() > y) != (q.y() > y)) xs.push_back(p.x() + (y - p.y()) * (q.x() - p.x()) / (q.y() - p.y()));
      }
    };
    for (const auto& poly : area.polygons) {
      add_ring(poly.outer);
      for (const auto& h : poly.holes) add_ring(h);
    }
    std::sort(xs.begin(), xs.end());
    for (std::size_t k = 0; k + 1 < xs.size(); k += 2) {
      // Cells whose centre x lies in [xs[k], xs[k+1]).
      const int i0 = std::max(0, static_cast<int>(std::ceil((xs[k] - t.x0) / t.resolution_m - 0.5)));
      const int i1 = std::min(t.nx - 1, static_cast<int>(std::ceil((xs[k + 1] - t.x0) / t.resolution_m - 0.5)) - 1);
      for (int i = i0; i <= i1; ++i) t.cell_state[static_cast<std::size_t>(j) * t.nx + i] = CellState::kNoSurface;
    }
  }
}

}  // namespace

RasterPlan plan_raster(const scene::Scene& scene, const SamplingOptions& options) {
  const Aabb3& sb = scene.bounds();
  // Default area: the frame's extent, else the scene's XY bounds. (The bounds of a DEM run
  // from its first to its last cell centre, so as the area of a DEM's own frame they would put
  // the centres of its north row and east column on the boundary, outside.)
  const auto& fr = options.frame;
  RasterPlan plan;
  plan.area = options.area ? *options.area
              : fr         ? geometry::rectangle({fr->x0, fr->y0}, {fr->x0 + fr->nx * fr->resolution_m, fr->y0 + fr->ny * fr->resolution_m})
                           : geometry::rectangle(sb.min.head<2>(), sb.max.head<2>());
  if (plan.area.empty()) throw_usage_error("the area of interest is empty");
  const double r = options.frame              ? options.frame->resolution_m
                   : options.resolution_m > 0.0 ? options.resolution_m
                                                : default_resolution(plan.area.area());
  if (!(r > 0.0) || !std::isfinite(r)) throw_usage_error("--resolution must be a positive number of metres");
  const auto [lo, hi] = plan.area.bounds();
  plan.frame.x0 = options.frame ? options.frame->x0 : lo.x();
  plan.frame.y0 = options.frame ? options.frame->y0 : lo.y();
  plan.frame.resolution_m = r;
  plan.nx = options.frame ? options.frame->nx : std::ceil((hi.x() - lo.x()) / r - 1e-9);
  plan.ny = options.frame ? options.frame->ny : std::ceil((hi.y() - lo.y()) / r - 1e-9);
  // Doubles, not integers: huge coordinates over a fine resolution overflow any integer count.
  if (!(plan.nx * plan.ny <= static_cast<double>(options.max_samples)))
    throw_usage_error(fmt::format("--resolution {:g} m gives {:.3g} cells, more than the limit of {}; use a coarser resolution", r,
                                  plan.nx * plan.ny, options.max_samples));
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
  mark_inside(plan.area, t);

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
  check_time_budget("building the sample raster");
  std::vector<double> cx, cy;
  std::vector<std::int32_t> cell_of;  // -1: padding
  cx.reserve(queries), cy.reserve(queries), cell_of.reserve(queries);
  for (int j = 0; j < t.ny; ++j) {
    if ((j & 63) == 0) check_time_budget("building the sample raster");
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
  scene.top_surface_many(n, cx.data(), cy.data(), z.data(), nx.data(), ny.data(), nz.data());
  check_time_budget("building the sample raster");
  const float cell_area = static_cast<float>(t.resolution_m * t.resolution_m);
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
    t.area_m2.push_back(cell_area);
    t.cell.push_back(cell_of[k]);
  }
  return t;
}

Target build_raster_target(const scene::Scene& scene, const SamplingOptions& options) {
  const RasterPlan plan = plan_raster(scene, options);
  check_memory(plan.nx * plan.ny * kTargetBytesPerCell,
               fmt::format("the {:.0f} x {:.0f} sample raster at --resolution {:g} m", plan.nx, plan.ny, plan.frame.resolution_m));
  Target t = build_raster_band(scene, plan, 0, plan.frame.ny);
  if (t.x.empty()) throw Error(ErrorCategory::kInput, "the area of interest misses the surface: no cell has geometry under it");
  return t;
}

SamplingOptions site_sampling(const site::Site& site) {
  SamplingOptions s;
  s.area = site.area;
  if (site.resolution_m) s.resolution_m = *site.resolution_m;
  if (site.grid) s.frame = RasterFrame{site.grid->x0, site.grid->y0, site.grid->cell_m, site.grid->nx, site.grid->ny};
  return s;
}

Target build_site_target(const site::Site& site) { return build_raster_target(site.scene, site_sampling(site)); }

}  // namespace vantage::coverage
