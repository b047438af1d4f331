#pragma once
/// Raster coverage traced in tiles: bands of rows of the target raster, built, traced and reduced
/// one at a time, so that only one band's samples and kernel index are held at once — the target
/// of a city-scale audit does not fit in memory whole. The results are those of one untiled run
/// bit for bit: band samples are the whole raster's doubles (Target::row0), every total is an
/// exact sum (core/exact_sum.hpp), and the holes are labelled across band edges.
#include <cstddef>
#include <cstdint>
#include <functional>
#include <vector>

#include "vantage/camera/frustum.hpp"
#include "vantage/coverage/metrics.hpp"
#include "vantage/coverage/result.hpp"
#include "vantage/coverage/sampling.hpp"
#include "vantage/coverage/target.hpp"
#include "vantage/coverage/visibility.hpp"
#include "vantage/scene/scene.hpp"

namespace vantage::coverage {

/// Bytes a target cell costs while its tile is traced: the band target (samples, states), the
/// kernel's bucket index and the per-sample results.
inline constexpr double kTileBytesPerCell = 128.0;
/// Bytes a cell costs for the whole run: the best GSD of each seen sample (for exact
/// percentiles) and the hole labels of two rows.
inline constexpr double kRunBytesPerCell = 4.0;

/// Rows per tile so that one tile takes half of what `budget_bytes` leaves after `in_use_bytes`
/// and the whole run's per-cell cost (the other half is headroom): a multiple of 4 (the kernel's bucket rows, so that a tile's
/// packets are the whole raster's), at least 4, at most the raster's rows. O(1).
int tile_rows_for_budget(const RasterFrame& frame, std::size_t budget_bytes, std::size_t in_use_bytes);

/// Accumulates the metrics of a raster target band by band, in raster order: areas and the
/// multiplicity histogram as exact sums, the best GSD of every seen sample, and the uncovered
/// regions by union-find over two rows of labels. finish() gives what compute_metrics gives on
/// the whole target and its result.
class BandMetrics {
 public:
  explicit BandMetrics(int nx);
  /// Adds the next band (bands in order, each Target::row0 = the previous band's end).
  void add(const Target& band, const CoverageResult& result);
  CoverageMetrics finish(std::size_t max_holes = 10);
  /// After finish(): the best GSD of every seen sample, ascending (moved out).
  std::vector<float> release_gsd() { return std::move(gsd_); }

 private:
  struct Region {
    ExactSum area, sx, sy;
    std::size_t cells = 0;
    std::uint64_t first_cell = 0;  // raster order of the region's first cell (find_holes' discovery order)
    std::int64_t parent = -1;      // -1: a root
  };
  std::int64_t root(std::int64_t r);
  void unite(std::int64_t a, std::int64_t b);
  int nx_;
  std::vector<std::int64_t> prev_, cur_;  // labels of the last row and the current row (-1: covered)
  std::vector<Region> regions_;
  std::vector<ExactSum> histogram_;
  ExactSum target_area_, covered_area_;
  std::size_t samples_ = 0, covered_ = 0;
  std::vector<float> gsd_;
};

/// What a tiled audit gives for the whole target.
struct TiledCoverage {
  CoverageResult totals;    ///< per-camera arrays and ray counts of the whole target; no per-sample arrays
  CoverageMetrics metrics;  ///< as compute_metrics on the whole target
  RasterFrame frame;        ///< the whole raster
  int tiles = 0;            ///< bands traced (bands without a surface cell count)
  int rows_per_tile = 0;
  std::size_t largest_tile_samples = 0;
  std::vector<float> seen_gsd_cm;  ///< best GSD of every seen sample, ascending
};

class BandExchange;

/// Called with each band and its result, in raster order (to write per-cell outputs by blocks).
using TileSink = std::function<void(const Target& band, const CoverageResult& result)>;

/// Traces `cameras` over the raster of `sampling` in bands of `rows_per_tile` rows (rounded up
/// to a multiple of 4; 0 = tile_rows_for_budget with the memory budget), each band's kernel built,
/// traced and dropped before the next. `progress` gets the fraction of bands done. Identical to
/// VisibilityKernel::accumulate + compute_metrics on build_raster_target, on any tiling and thread
/// count. Throws vantage::Error when no cell has a surface under it, or as plan_raster.
/// Cost: the untiled trace plus one footprint cull per camera and band.
///
/// With an `exchange` (coverage/band_exchange.hpp) the bands are shared among its ranks: rank 0
/// traces its own, receives the others' in raster order and returns what a one-process run
/// returns (the sink sees every band); another rank traces its bands, sends them and returns
/// only `tiles` (its bands) and the frame. Throws vantage::Error when another rank failed.
TiledCoverage audit_raster_tiled(const scene::Scene& scene, const SamplingOptions& sampling,
                                 const std::vector<camera::Pose>& cameras, const VisibilityOptions& options,
                                 int rows_per_tile = 0, const TileSink& sink = {},
                                 const std::function<void(double)>& progress = {}, BandExchange* exchange = nullptr);

}  // namespace vantage::coverage
