#pragma once
/// The paper's waypoint lattice (Section 2.2.1): a triangulation Δ(λ, x0, y0) of equilateral
/// triangles of side √3·R, R the footprint radius of eq. 3. The Voronoi cell of a lattice
/// vertex is a regular hexagon of circumradius R, so a camera over every vertex whose hexagon
/// meets the area covers it completely on flat ground. λ, x0, y0 are searched (seeded random
/// trials) to need the fewest vertices; an optional altitude sweep lowers the altitude in steps
/// while the count holds (the paper: from Zmin = 120 m down in 1 m steps).
#include <cstddef>
#include <cstdint>
#include <vector>

#include "vantage/core/budget.hpp"
#include "vantage/core/types.hpp"
#include "vantage/geometry/polygon.hpp"

namespace vantage::plan {

/// Δ(λ, x0, y0): vertices (x0, y0) + i·a + j·b with a = s·(cos λ, sin λ), b = s·(cos(λ+60°),
/// sin(λ+60°)), s = √3·R.
struct TriangularLattice {
  double lambda_rad = 0.0;  ///< in [0, π/3)
  double x0_m = 0.0, y0_m = 0.0;
  double radius_m = 1.0;  ///< R: hexagon circumradius; the side is √3·R

  double side_m() const;
  Vec2 vertex(long i, long j) const;
};

/// Kershner's bound ⌈A / ((3√3/2)·R²)⌉: no fewer discs of radius R cover a region of area A as
/// the region grows (a regular hexagon of circumradius R is the most a disc covers in a tiling).
std::size_t kershner_bound(double area_m2, double radius_m);

/// What a random placement typically needs, boundary included: the area of the region grown by a
/// hexagon (Steiner's formula, averaged over orientations: A + P·6R/(2π) + A_hex) over A_hex.
double expected_lattice_count(double area_m2, double perimeter_m, double radius_m);

/// Vertices of `lattice` whose hexagon has a positive-area overlap with `polygon` (outer ring
/// minus holes), in (j, i) raster order. O(vertices · polygon edges).
std::vector<Vec2> covering_vertices(const geometry::Polygon& polygon, const TriangularLattice& lattice,
                                    const Budget& budget = {});

struct LatticeParams {
  /// Height of the waypoints above the highest target surface (m): R = height · tan(α/2).
  double height_m = 120.0;
  double fov_deg = 90.0;  ///< full cone angle α
  /// Altitude sweep step (m): 0 = no sweep; else lower the height in these steps, not below
  /// min_height_m, while the total count does not grow, and keep the lowest.
  double z_step_m = 0.0;
  double min_height_m = 4.0;
  /// Random (λ, x0, y0) trials per polygon and height; the first trial is λ = 0 at the
  /// polygon's first vertex, so that results are reproducible and never worse than that. Each
  /// sweep step also tries the previous step's best, scaled to the new radius.
  int trials = 256;
  std::uint64_t seed = 1;
  /// The trials stop at it with the best lattice so far (trial 0 always runs); enumerating a
  /// lattice's nodes throws past it.
  Budget budget;
  /// Throws vantage::Error (kUsage) naming the CLI option that is out of range.
  void validate() const;
};

struct LatticePolygonChoice {
  TriangularLattice lattice;
  std::size_t count = 0;
  std::size_t kershner = 0;
  double expected = 0.0;  ///< expected_lattice_count of the polygon
};

struct LatticeSweepStep {
  double height_m = 0.0;
  std::size_t count = 0;
};

struct LatticeResult {
  std::vector<Vec2> xy;      ///< waypoint positions (all polygons)
  double height_m = 0.0;     ///< chosen height above the highest surface
  double radius_m = 0.0;     ///< R at that height
  std::size_t kershner = 0;  ///< sum over polygons
  double expected = 0.0;     ///< sum over polygons
  std::vector<LatticePolygonChoice> polygons;
  std::vector<LatticeSweepStep> sweep;  ///< heights tried, highest first (one entry without sweep)
};

/// Best lattice for each polygon of `area` at params.height_m (and the sweep). Validates params;
/// throws kUsage for an empty area. Deterministic for a seed. O(trials · vertices · edges) per
/// height.
LatticeResult plan_lattice(const geometry::MultiPolygon& area, const LatticeParams& params);

}  // namespace vantage::plan
