#pragma once
/// Metrics of a 3D surface target (--target surface) split by class (ground, roof, facade), and
/// per mesh triangle for coverage.ply.
#include <array>
#include <cstdint>
#include <vector>

#include "vantage/camera/frustum.hpp"
#include "vantage/coverage/result.hpp"
#include "vantage/coverage/target.hpp"
#include "vantage/coverage/visibility.hpp"

namespace vantage::coverage {

/// One class's figures. GSD and incidence are over its seen samples (best per sample).
struct ClassMetrics {
  SurfaceClass surface_class = SurfaceClass::kGround;
  std::size_t samples = 0;
  double area_m2 = 0.0, covered_area_m2 = 0.0;
  double coverage = 0.0;                          ///< covered / area, 0 for an empty class
  std::vector<double> multiplicity_histogram_m2;  ///< [k] = area seen by exactly k cameras
  double gsd_median_cm = 0.0, gsd_p95_cm = 0.0;
  double incidence_median_deg = 0.0, incidence_mean_deg = 0.0;  ///< smallest angle between normal and a view ray
  /// Area seen from at least two directions at least `min_separation_deg` apart (the usual
  /// condition for multi-view reconstruction), and its share of the class area.
  double multi_view_area_m2 = 0.0, multi_view_share = 0.0;
};

struct SurfaceMetrics {
  std::array<ClassMetrics, 3> classes;  ///< indexed by SurfaceClass
  double min_separation_deg = 20.0;
  std::vector<std::uint32_t> face_seen_count;    ///< per mesh triangle: most cameras seeing one of its samples
  std::vector<float> face_coverage;              ///< per mesh triangle: share of its area seen
  std::vector<std::uint32_t> face_median_count;  ///< per mesh triangle: median cameras over its (equal-area) samples
};

/// Class and face metrics of a surface target. `sets` are the cameras' visible sets (the same
/// cameras as `result`), `cameras` their poses. At most the first 64 cameras seeing a sample
/// are compared for the direction test. O(samples + seen pairs). Throws kInternal when the
/// target is not a surface target.
SurfaceMetrics compute_surface_metrics(const Target& target, const CoverageResult& result, const VisibleSets& sets,
                                       const std::vector<camera::Pose>& cameras, double min_separation_deg = 20.0);

}  // namespace vantage::coverage
