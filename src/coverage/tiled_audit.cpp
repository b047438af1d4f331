#include "vantage/coverage/tiled_audit.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numeric>

#include "vantage/core/budget.hpp"
#include "vantage/core/error.hpp"
#include "vantage/core/process_memory.hpp"
#include "vantage/coverage/band_exchange.hpp"

namespace vantage::coverage {

namespace {
// A tiled run holds one band at a time, so it may cover rasters far beyond the untiled limit.
constexpr std::size_t kTiledMaxCells = 10'000'000'000;
constexpr int kBucketRows = 4;  // the kernel's bucket height (visibility.cpp kBucketCells)
}  // namespace

int tile_rows_for_budget(const RasterFrame& frame, std::size_t budget_bytes, std::size_t in_use_bytes) {
  const double cells = static_cast<double>(frame.nx) * frame.ny;
  const double left = static_cast<double>(budget_bytes) - static_cast<double>(in_use_bytes) - cells * kRunBytesPerCell;
  // Half of what is left: the rest absorbs what grows during the run (the kept GSDs, the output
  // writers' caches) and the allocator's slack between tiles.
  const double rows = std::floor(0.5 * left / (static_cast<double>(frame.nx) * kTileBytesPerCell) / kBucketRows) * kBucketRows;
  return static_cast<int>(
      std::clamp(rows, static_cast<double>(kBucketRows), static_cast<double>(std::max(frame.ny, kBucketRows))));
}

BandMetrics::BandMetrics(int nx) : nx_(nx), prev_(static_cast<std::size_t>(nx), -1), cur_(static_cast<std::size_t>(nx), -1) {}

std::int64_t BandMetrics::root(std::int64_t r) {
  std::int64_t top = r;
  while (regions_[static_cast<std::size_t>(top)].parent >= 0) top = regions_[static_cast<std::size_t>(top)].parent;
  while (regions_[static_cast<std::size_t>(r)].parent >= 0) {  // path compression
    const std::int64_t next = regions_[static_cast<std::size_t>(r)].parent;
    regions_[static_cast<std::size_t>(r)].parent = top;
    r = next;
  }
  return top;
}

void BandMetrics::unite(std::int64_t a, std::int64_t b) {
  a = root(a), b = root(b);
  if (a == b) return;
  // The region seen first stays the root: its first cell is the merged region's.
  if (regions_[static_cast<std::size_t>(b)].first_cell < regions_[static_cast<std::size_t>(a)].first_cell) std::swap(a, b);
  Region& ra = regions_[static_cast<std::size_t>(a)];
  Region& rb = regions_[static_cast<std::size_t>(b)];
  ra.area += rb.area, ra.sx += rb.sx, ra.sy += rb.sy;
  ra.cells += rb.cells;
  rb.parent = a;
}

void BandMetrics::add(const Target& t, const CoverageResult& r) {
  for (std::size_t s = 0; s < t.size(); ++s) {
    const double a = t.area_m2[s];
    const std::uint32_t k = r.count[s];
    if (k >= histogram_.size()) histogram_.resize(k + 1);
    target_area_ += a;
    histogram_[k] += a;
    if (k > 0) {
      covered_area_ += a;
      ++covered_;
      gsd_.push_back(r.best_gsd_cm[s]);
    }
  }
  samples_ += t.size();
  // Uncovered regions, 8-connected, labelled row by row: a cell joins the labels of its left,
  // upper-left, upper and upper-right neighbours.
  for (int j = 0; j < t.ny; ++j) {
    std::fill(cur_.begin(), cur_.end(), -1);
    for (int i = 0; i < nx_; ++i) {
      const std::size_t c = static_cast<std::size_t>(j) * nx_ + i;
      const std::int32_t s = t.cell_sample[c];
      if (s < 0 || r.count[static_cast<std::size_t>(s)] != 0) continue;
      std::int64_t label = -1;
      auto join = [&](std::int64_t l) {
        if (l < 0) return;
        if (label < 0) label = root(l);
        else unite(label, l), label = root(label);
      };
      if (i > 0) join(cur_[i - 1]), join(prev_[i - 1]);
      join(prev_[i]);
      if (i + 1 < nx_) join(prev_[i + 1]);
      if (label < 0) {
        label = static_cast<std::int64_t>(regions_.size());
        regions_.emplace_back();
        regions_.back().first_cell = static_cast<std::uint64_t>(t.row0 + j) * static_cast<std::uint64_t>(nx_) + i;
      }
      Region& g = regions_[static_cast<std::size_t>(label)];
      const double a = t.area_m2[static_cast<std::size_t>(s)];
      g.area += a;
      g.sx += a * t.x[static_cast<std::size_t>(s)];
      g.sy += a * t.y[static_cast<std::size_t>(s)];
      ++g.cells;
      cur_[i] = label;
    }
    std::swap(prev_, cur_);
  }
}

CoverageMetrics BandMetrics::finish(std::size_t max_holes) {
  CoverageMetrics m;
  m.samples = samples_;
  m.covered_samples = covered_;
  for (const auto& h : histogram_) m.multiplicity_histogram_m2.push_back(h.value());
  if (m.multiplicity_histogram_m2.empty()) m.multiplicity_histogram_m2.push_back(0.0);
  m.target_area_m2 = target_area_.value();
  m.covered_area_m2 = covered_area_.value();
  m.uncovered_area_m2 = m.target_area_m2 - m.covered_area_m2;
  m.coverage = m.target_area_m2 > 0 ? m.covered_area_m2 / m.target_area_m2 : 0.0;
  set_gsd_statistics(gsd_, m);
  // The regions in find_holes' discovery order (their first cell in raster order), then largest
  // first with ties in that order.
  std::vector<const Region*> roots;
  for (const auto& g : regions_)
    if (g.parent < 0) roots.push_back(&g);
  std::sort(roots.begin(), roots.end(), [](const Region* a, const Region* b) { return a->first_cell < b->first_cell; });
  std::vector<Hole> holes;
  for (const Region* g : roots) {
    Hole h;
    h.area_m2 = g->area.value();
    h.centroid = Vec2(g->sx.value() / h.area_m2, g->sy.value() / h.area_m2);
    h.cells = g->cells;
    holes.push_back(h);
  }
  std::stable_sort(holes.begin(), holes.end(), [](const Hole& a, const Hole& b) { return a.area_m2 > b.area_m2; });
  m.hole_count = holes.size();
  if (holes.size() > max_holes) holes.resize(max_holes);
  m.holes = std::move(holes);
  return m;
}

TiledCoverage audit_raster_tiled(const scene::Scene& scene, const SamplingOptions& sampling,
                                 const std::vector<camera::Pose>& cameras, const VisibilityOptions& options, int rows_per_tile,
                                 const TileSink& sink, const std::function<void(double)>& progress, BandExchange* exchange) {
  SamplingOptions s = sampling;
  s.max_samples = std::max(s.max_samples, kTiledMaxCells);
  const RasterPlan plan = plan_raster(scene, s);
  const RasterFrame& f = plan.frame;
  options.budget.check_memory(
      plan.nx * plan.ny * kRunBytesPerCell,
      fmt::format("the per-cell results of the {:.0f} x {:.0f} raster at `resolution` {:g} m", plan.nx, plan.ny, f.resolution_m));
  int rows = rows_per_tile > 0 ? (rows_per_tile + kBucketRows - 1) / kBucketRows * kBucketRows
                               : tile_rows_for_budget(f, options.budget.memory_bytes(), resident_memory_bytes());
  // Several ranks: at least 4 tiles per rank, so that every rank has work and a dense stretch of
  // cameras is shared (every rank computes the same rows from the same raster).
  if (rows_per_tile <= 0 && exchange && exchange->size() > 1) {
    const int share = f.ny / (4 * exchange->size());
    rows = std::max(kBucketRows, std::min(rows, share / kBucketRows * kBucketRows));
  }
  if (exchange) rows = exchange->share(rows);  // the budget is per process: rank 0's tiles hold
  TiledCoverage out;
  out.frame = f;
  out.rows_per_tile = rows;
  const std::size_t nc = cameras.size();
  CoverageResult& tot = out.totals;
  tot.camera_seen.assign(nc, 0);
  tot.camera_unique.assign(nc, 0);
  tot.camera_seen_area_sum.assign(nc, ExactSum{});
  tot.camera_unique_area_sum.assign(nc, ExactSum{});
  BandMetrics metrics(f.nx);
  const int tiles = (f.ny + rows - 1) / rows;
  const int rank = exchange ? exchange->rank() : 0;
  // One band traced here: its target built, the kernel run and dropped.
  const auto trace = [&](int t, Target& band, CoverageResult& r) {
    // The allocator keeps the last tile's freed memory mapped: give it back, so that the budget
    // check below sees what is really in use.
    if (t > 0) release_free_memory();
    // Checked before the band is built: the estimate covers its target, index and results.
    options.budget.check_memory(
        static_cast<double>(f.nx) * std::min(rows, f.ny - t * rows) * kTileBytesPerCell,
        fmt::format("a tile of {} x {} cells (rows of the raster at `resolution` {:g} m across the `area`)", f.nx,
                    std::min(rows, f.ny - t * rows), f.resolution_m));
    band = build_raster_band(scene, plan, t * rows, rows);
    if (band.size() > 0) r = VisibilityKernel(scene, band, options).accumulate(cameras);
  };
  for (int t = 0; t < tiles; ++t) {
    options.budget.check("the tiled audit");
    const int owner = exchange ? exchange->owner(t) : 0;
    Target band;
    CoverageResult r;
    if (rank != 0) {
      // A worker rank: trace its own bands, hand them to rank 0, keep nothing.
      if (owner != rank) continue;
      if (exchange->stop_requested()) throw Error(ErrorCategory::kInternal, "stopped: rank 0 failed");
      trace(t, band, r);
      exchange->send(t, encode_band(band, r));
      ++out.tiles;
      continue;
    }
    if (owner == 0) {
      trace(t, band, r);
    } else {
      release_free_memory();
      decode_band(exchange->receive(t, owner), band, r);
      // A rank given other files traces another raster or other cameras: refuse to mix them.
      if (band.nx != f.nx || band.row0 != t * rows || band.x0 != f.x0 || band.y0 != f.y0 || band.resolution_m != f.resolution_m ||
          (band.size() > 0 && r.camera_seen.size() != nc))
        throw Error(ErrorCategory::kInput,
                    fmt::format("rank {} traced another target or other cameras for tile {}: every rank must "
                                "run the same command on the same files",
                                owner, t + 1));
    }
    if (band.size() > 0) {
      tot.rays_cast += r.rays_cast;
      tot.footprint_pairs += r.footprint_pairs;
      tot.cameras_below_surface = r.cameras_below_surface;  // the same for every band
      for (std::size_t c = 0; c < nc; ++c) {
        tot.camera_seen[c] += r.camera_seen[c];
        tot.camera_unique[c] += r.camera_unique[c];
        tot.camera_seen_area_sum[c] += r.camera_seen_area_sum[c];
        tot.camera_unique_area_sum[c] += r.camera_unique_area_sum[c];
      }
      out.largest_tile_samples = std::max(out.largest_tile_samples, band.size());
    }
    metrics.add(band, r);
    if (sink) sink(band, r);
    ++out.tiles;
    if (progress) progress(static_cast<double>(t + 1) / tiles);
  }
  if (rank != 0) return out;  // rank 0 holds the totals
  tot.camera_seen_area_m2.resize(nc);
  tot.camera_unique_area_m2.resize(nc);
  for (std::size_t c = 0; c < nc; ++c) {
    tot.camera_seen_area_m2[c] = tot.camera_seen_area_sum[c].value();
    tot.camera_unique_area_m2[c] = tot.camera_unique_area_sum[c].value();
  }
  out.metrics = metrics.finish();
  out.seen_gsd_cm = metrics.release_gsd();
  if (out.metrics.samples == 0)
    throw Error(ErrorCategory::kInput, "the area of interest misses the surface: no cell has geometry under it");
  return out;
}

}  // namespace vantage::coverage
