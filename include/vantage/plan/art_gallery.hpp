#pragma once
/// The paper's Algorithm 1 (Section 3.2.1): vantage waypoints for a polygon area G with prism
/// obstacles G_1 … G_k (footprints with heights; the top faces E_i are the roofs).
///
/// Step I: the free space P = G minus the footprints is triangulated (constrained Delaunay); the
/// holes are joined to the outer ring by k non-crossing diagonals taken from that triangulation
/// (a shortest spanning tree over the rings), which cuts P into a simple polygon of
/// n + n_1 + … + n_k + 2k vertex copies; the enlargement by the top faces adds the roofs, each
/// triangulated on its n_i vertices. Every component is 3-coloured by a walk over its dual tree
/// (Fisk), and each contributes its smallest colour class, so that the count never exceeds
/// (n + 2n_1 + … + 2n_k + 2k)/3. Step II gives each waypoint its altitude by lines 9–16.
#include <array>
#include <cstddef>
#include <string>
#include <vector>

#include "vantage/core/budget.hpp"
#include "vantage/core/types.hpp"
#include "vantage/geometry/extrude.hpp"
#include "vantage/geometry/polygon.hpp"

namespace vantage::plan {

struct ArtGalleryParams {
  double fov_deg = 90.0;  ///< α (Table 4: θ = π/2)
  double zmin_m = 4.0;    ///< Zmin (Table 4: H_min = 4 m)
  double zmax_m = 120.0;  ///< Zmax
  double c2_m = 0.5;      ///< clearance above an obstacle (Table 4: c2 = 0.5 m)
  /// c: the ground's relief, |z_g| ≤ c off the obstacles (Table 4: c = 0.2 m; --relief-c). The
  /// CLI raises it to the relief measured on the target when that is more.
  double ground_relief_m = 0.2;
  Budget budget;  ///< joining the holes throws past it (no result before the end)
  /// The paper's z = 0: every altitude of Step II (Zmin, Zmax, c, b) is measured from this local
  /// z. The CLI takes the lowest ground sample, so that a scene on terrain far above the datum
  /// of its coordinates is handled as the paper's flat-ground scene shifted up.
  double datum_z_m = 0.0;
  /// Throws vantage::Error (kUsage) naming the CLI option that is out of range.
  void validate() const;
};

/// Which branch of Step II set a waypoint's altitude.
enum class AltitudeRule {
  kLine11,  ///< not a vertex of any E_i, G_i: z = max{Zmin, c + d_l / tan(α/2)}
  kLine13,  ///< a vertex of some E_i, G_i: z = max{Zmin, b + c2 + d̂ / tan(α/2)}
};

struct ArtGalleryWaypoint {
  Vec3 position = Vec3::Zero();
  AltitudeRule rule = AltitudeRule::kLine11;
  double reach_m = 0.0;  ///< d_l or d̂: the horizontal distance the cone must reach
  bool clamped = false;  ///< the rule asked for more than Zmax (the while loop's bound)
};

/// Counts of one area polygon, for the bound and the report.
struct ArtGalleryPolygonStats {
  std::size_t n = 0;                                   ///< vertices of the area polygon's outer ring
  std::size_t k = 0;                                   ///< holes: obstacles plus the area's own holes
  std::size_t obstacle_vertices = 0;                   ///< n_1 + … + n_k of the obstacles
  std::size_t area_hole_vertices = 0;                  ///< vertices of the area's own holes (no top face)
  std::size_t copies = 0;                              ///< vertex copies of the cut polygon: n + Σ hole vertices + 2k
  std::size_t triangles = 0;                           ///< of the free space
  std::array<std::size_t, 3> colour_classes{0, 0, 0};  ///< ground component's class sizes
  std::size_t roof_guards = 0;                         ///< smallest classes of the roofs, summed
  std::size_t bound = 0;                               ///< ⌊(n + 2Σn_i + 2k)/3⌋ (area holes count once, + 2 each)
  std::vector<std::array<Vec2, 2>> diagonals;          ///< the k hole-joining diagonals
};

struct ArtGalleryResult {
  std::vector<ArtGalleryWaypoint> waypoints;
  std::size_t bound = 0;  ///< sum of the polygons' bounds
  std::vector<ArtGalleryPolygonStats> polygons;
  std::vector<std::string> warnings;  ///< clamped altitudes and the like
};

/// Algorithm 1 over every polygon of `area`, each with the obstacles inside it. Throws
/// vantage::Error (kInput) when an obstacle is not strictly inside the area, obstacles overlap,
/// a footprint has a courtyard, or a polygon cannot be triangulated; kUsage for bad params.
/// O(v log v + v·k) for v vertices.
ArtGalleryResult plan_art_gallery(const geometry::MultiPolygon& area, const std::vector<geometry::Prism>& obstacles,
                                  const ArtGalleryParams& params);

}  // namespace vantage::plan
