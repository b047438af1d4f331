#pragma once
/// "Will it reconstruct?": per-sample reconstructability from the views that see a sample, with
/// the pair heuristic of Smith et al. 2018 ("Aerial path planning for urban scene
/// reconstruction"), and the view graph of the cameras (coverage/view_graph.hpp).
///
/// For a sample seen by views i, j within d_max, summed over pairs:
///   q = σ(α; α₀, k₀) · min(1 − l_i/d_max, 1 − l_j/d_max) · (1 − σ(α; α₁, k₁)) · min(cos θ_i, cos θ_j)
/// with α the angle between the two viewing directions, l the slant range, θ the angle to the
/// surface normal, σ(x; x₀, k) = 1/(1 + e^(−k(x − x₀))); the paper's constants α₀ = π/16,
/// k₀ = 32, α₁ = π/4, k₁ = 8. Views at d_max or farther do not count.
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <utility>
#include <vector>

#include "vantage/camera/frustum.hpp"
#include "vantage/coverage/sampling.hpp"
#include "vantage/coverage/target.hpp"
#include "vantage/coverage/view_graph.hpp"
#include "vantage/coverage/visibility.hpp"
#include "vantage/scene/scene.hpp"

namespace vantage::coverage {

/// The sigmoids' constants: Smith et al. 2018's published values by default.
struct ReconstructionConstants {
  double alpha0_rad = M_PI / 16.0;  ///< σ(α; α₀, k₀): parallax below ~11° scores little (triangulation)
  double k0 = 32.0;
  double alpha1_rad = M_PI / 4.0;  ///< 1 − σ(α; α₁, k₁): parallax above ~45° scores little (matching)
  double k1 = 8.0;
};

struct ReconstructionOptions {
  /// d_max of the heuristic, m: views at this slant range or farther do not count. 0 = unset
  /// (default_reconstruction_dmax gives the CLI's default).
  double dmax_m = 0.0;
  /// A sample reconstructs when q ≥ target (share_at_target). Default 1: about two pairs at good
  /// parallax (each scores up to ~0.97 · range term · incidence term) seen from well inside d_max.
  double target = 1.0;
  ReconstructionConstants constants;
  /// The bound on the O(k²) pairs: a sample seen by more views than this keeps this many, chosen
  /// round-robin over direction bins (8 azimuth sectors × 3 rings off the normal, best score
  /// (1 − l/d_max)·cos θ first in each bin). Exact where k ≤ max_views.
  std::size_t max_views = 24;
  // The view graph: cameras i and j are linked when the samples they co-see (both among the kept
  // views) at a parallax in [link_min_parallax_deg, link_max_parallax_deg] and a GSD ratio ≤
  // link_max_gsd_ratio cover at least max(link_min_area_m2, link_min_overlap · the smaller of
  // the two cameras' areas within d_max).
  double link_min_parallax_deg = 3.0;   ///< COLMAP's and OpenSfM's triangulation floors are 1.5–2°: margin above them
  double link_max_parallax_deg = 45.0;  ///< feature matching (SIFT) fails beyond ~40–50° of viewpoint change
  double link_max_gsd_ratio = 2.0;      ///< scale change a matcher handles well (issue 27)
  double link_min_overlap = 0.1;        ///< share of the smaller footprint: enough tie points to orient a pair
  double link_min_area_m2 = 0.0;
  /// Throws a usage error naming the parameter that is out of range (`dmax_m` must be positive).
  void validate() const;
};

/// The default d_max: twice the median, over the cameras, of the height above the surface under
/// each camera divided by the cosine of its optical axis' angle off nadir (at most 60°; the cone
/// looks at nadir) — twice the typical range at the centre of a photo. Cameras with no surface
/// under them are skipped; 0 when none has. O(cameras) top-surface queries.
double default_reconstruction_dmax(const scene::Scene& scene, const std::vector<camera::Pose>& cameras,
                                   const VisibilityOptions& visibility);

/// Per sample of one target (or band): q, the largest pairwise parallax (degrees, 0 below two
/// views), tri_error_cm = min over pairs of max(GSD_i, GSD_j) / sin α (the depth precision of the
/// best pair; NaN below two views), and the views within d_max.
struct SampleReconstruction {
  std::vector<float> recon, parallax_deg, tri_error_cm;
  std::vector<std::uint32_t> views;
};

/// What a whole target gives: area-weighted statistics and the blocks.
struct Reconstruction {
  ReconstructionOptions options;
  double target_area_m2 = 0.0;
  double mean = 0.0;             ///< area-weighted mean of q over all target samples (unseen = 0)
  double p05 = 0.0;              ///< area-weighted 5th percentile of q
  double share_at_target = 0.0;  ///< area share with q ≥ target
  /// Area share of the target by views within d_max, Pix4D's classes: 0, 1, 2, 3, 4, 5+.
  std::array<double, 6> views_histogram{};
  double parallax_p50_deg = 0.0;  ///< area-weighted median of the largest parallax, samples with 2+ views
  std::size_t links = 0;          ///< edges of the view graph
  ViewGraphBlocks graph;
  std::size_t samples_over_bound = 0;  ///< samples seen by more than max_views views (bounded)
  std::size_t blind_cameras = 0;       ///< cameras that see no target sample within d_max (unlinked, nothing to match)
};

/// Scores a target band by band (one call for an untiled target), in any order of bands: each
/// sample's quantities depend only on its own views, the pair areas and statistics are
/// accumulated exactly (fixed-point integers), so the tiled result is the untiled one bit for
/// bit, on any thread count.
class ReconstructionAccumulator {
 public:
  /// The cameras as the audit posed them, the visibility options it traced with (for the GSD of
  /// a view) and validated options (dmax_m set).
  ReconstructionAccumulator(std::vector<camera::Pose> cameras, const VisibilityOptions& visibility,
                            const ReconstructionOptions& options);
  /// Scores the samples of `band` from the cameras' visible sets over it (sets.cameras() must
  /// be the cameras'). Parallel over samples; O(Σ min(k, K)²). Returns the per-sample values.
  SampleReconstruction add(const Target& band, const VisibleSets& sets);
  /// add() with the sets traced here by a kernel over `band`.
  SampleReconstruction add(const scene::Scene& scene, const Target& band);
  /// The statistics and the view graph of every band added. Once.
  Reconstruction finish();

 private:
  std::vector<camera::Pose> cameras_;
  std::vector<camera::CameraAxes> axes_;
  VisibilityOptions visibility_;
  ReconstructionOptions options_;
  std::vector<float> angle_term_;              // σ(α; α₀, k₀)·(1 − σ(α; α₁, k₁)) on cos α (reconstruction.cpp)
  std::vector<std::uint64_t> recon_area_;      // (q, area) of every sample as area_key (reconstruction.cpp)
  std::vector<std::uint64_t> parallax_area_;   // (largest parallax, area), samples with 2+ views
  std::array<std::int64_t, 6> views_fixed_{};  // area by views, fixed point
  std::vector<std::int64_t> camera_area_fixed_;                          // per camera: area within d_max
  std::vector<std::pair<std::uint64_t, std::int64_t>> pair_area_fixed_;  // (i << 32 | j, area), sorted by key
  std::size_t over_bound_ = 0;
};

/// The reconstruction of a tiled audit: the raster of `sampling` (planned as audit_raster_tiled
/// plans it) in bands of `rows_per_tile` rows, each band built, its visible sets traced and
/// scored, then dropped. The same Reconstruction as one add() over the whole raster; no
/// per-sample values are kept. Cost: a second trace of the cameras (visible sets) plus the
/// pairs. Memory: 16 bytes per target cell (the percentiles), checked against the budget.
/// `band_hook`, when set, gets each band and its visible sets after they are scored (the
/// reachability of its unseen samples, coverage/reachability.hpp).
using BandHook = std::function<void(const Target& band, const VisibleSets& sets)>;
Reconstruction reconstruct_tiled(const scene::Scene& scene, const SamplingOptions& sampling, int rows_per_tile,
                                 const std::vector<camera::Pose>& cameras, const VisibilityOptions& visibility,
                                 const ReconstructionOptions& options, const BandHook& band_hook = {});

}  // namespace vantage::coverage
