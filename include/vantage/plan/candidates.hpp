#pragma once
/// Candidate viewpoints for vantage-set selection: a triangular lattice in XY per height above
/// the local top surface, inside the area (the paper's constraint (2)), kept only with clearance
/// C2 to every surface (constraint (4)).
#include <cstddef>
#include <vector>

#include "vantage/core/types.hpp"
#include "vantage/geometry/polygon.hpp"
#include "vantage/scene/scene.hpp"

namespace vantage::plan {

struct CandidateParams {
  /// Heights above the top surface under each candidate (m). Empty: `levels` heights
  /// max_height_m·k/levels (k = 1 … levels), those below min_height_m dropped.
  std::vector<double> heights_m;
  double min_height_m = 4.0;    ///< Zmin (the paper's Table 4: H_min = 4 m)
  double max_height_m = 120.0;  ///< Zmax (120 m: the usual legal ceiling above ground)
  int levels = 4;
  double fov_deg = 90.0;
  /// XY spacing at height h = spacing_factor · R(h): 0.5 puts about 14 candidates of one level
  /// over each surface point, enough for the greedy to choose among.
  double spacing_factor = 0.5;
  double clearance_m = 0.5;  ///< C2 (Table 4: c2 = 0.5 m)
  /// At most this many candidates: the lowest heights are left out first (a level at height h
  /// needs ∝ 1/h² candidates and each covers ∝ h²), then the spacing grows. 20 000 keeps
  /// tracing and set cover to about a second on this machine (bench --setcover: 10k candidates in
  /// 0.3 s) while a 120 m survey of 130 km² (Mt St Helens, ~2 800 waypoints) is still reachable.
  std::size_t max_candidates = 20000;
  /// Throws vantage::Error (kUsage) naming the CLI option that is out of range.
  void validate() const;
  /// The heights used (heights_m or the levels rule), ascending.
  std::vector<double> resolved_heights() const;
};

struct CandidateSet {
  std::vector<Vec3> positions;
  std::vector<double> height_m;         ///< height above the surface of each candidate
  std::size_t rejected_clearance = 0;   ///< too close to a surface (C2)
  std::size_t rejected_no_surface = 0;  ///< no surface under the XY position
  double spacing_scale = 1.0;           ///< > 1 when max_candidates enlarged the spacing
  /// Lowest heights left out to stay within max_candidates, before any spacing grows.
  std::vector<double> dropped_heights_m;
};

/// Candidates over `area` in `scene`. Validates params. Deterministic. O(candidates · log
/// triangles).
CandidateSet make_candidates(const scene::Scene& scene, const geometry::MultiPolygon& area, const CandidateParams& params);

}  // namespace vantage::plan
