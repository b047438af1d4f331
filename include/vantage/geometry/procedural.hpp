#pragma once
/// Deterministic procedural test scenes: a city of flat- and gable-roofed buildings, fractal
/// mountains and a flat plane. Pure functions (no I/O); the same parameters give the same mesh
/// bit for bit on the same build (hand-written hash and generator, no std distributions, no
/// order-dependent reductions). Frame: local ENU metres, min corner of the area at (0, 0).
#include <cstddef>
#include <cstdint>

#include "vantage/geometry/triangle_mesh.hpp"

namespace vantage::geometry {

/// Bounds of the target triangle count every generator accepts. The lower bound keeps the
/// ±10 % promise reachable with a city's buildings; the upper bound keeps memory under ~100 MB.
inline constexpr std::size_t kMinProceduralTriangles = 10'000;
inline constexpr std::size_t kMaxProceduralTriangles = 2'000'000;
/// Largest side accepted (metres): beyond tens of kilometres float copies for Embree lose
/// centimetre precision (DESIGN.md, frames and units).
inline constexpr double kMaxProceduralSize_m = 100'000.0;

/// A city laid out as rectangular blocks separated by streets, on a ground plane z = 0 that
/// covers [0, size_x_m] × [0, size_y_m]. Each block is cut into lots; most lots hold one building,
/// either a box (flat roof) or a gabled house (pitched roof, ridge along the longer side); a few
/// lots hold tall towers so that occlusion matters.
struct CityParams {
  std::uint64_t seed = 1;
  double size_x_m = 400.0;
  double size_y_m = 400.0;
  /// Target triangle count; the ground is tessellated to reach it (result within ~1 %).
  std::size_t triangles = 100'000;
  double street_width_m = 14.0;
  /// Range of block side lengths before they are stretched to fill the area exactly.
  double block_min_m = 50.0;
  double block_max_m = 110.0;
  /// Lots are split in two (at 35 … 65 %) until neither side exceeds this.
  double lot_max_m = 35.0;
  /// Smallest distance from a lot edge to a wall; each side draws from [setback, 2·setback].
  double setback_m = 2.0;
  /// Share of lots left without a building (parking, squares), in [0, 1).
  double empty_lot_share = 0.08;
  /// Wall height range of flat-roofed buildings; taller ones are likelier near the centre.
  double min_height_m = 6.0;
  double max_height_m = 45.0;
  /// Share of (non-tower) buildings that get a gabled roof, in [0, 1].
  double gabled_share = 0.35;
  /// Number of towers (flat roof, height in the tower range); fewer when fewer footprints are
  /// at least 12 m wide.
  int tower_count = 4;
  double tower_min_height_m = 90.0;
  double tower_max_height_m = 160.0;
  /// Close every building with a down-facing bottom at z = 0 (coincident with the ground and
  /// never visible from above). Surface samplers should skip down-facing triangles.
  bool building_bottoms = true;

  /// Throws vantage::Error (kUsage) naming the first bad field.
  void validate() const;
};

/// Fractal terrain: a ridged multifractal (sharp ridges, rounded valleys) over seeded gradient
/// noise with a domain warp, sampled on a regular grid over [0, size_x_m] × [0, size_y_m] and
/// rescaled so that heights span exactly [0, relief_m].
struct MountainParams {
  std::uint64_t seed = 1;
  double size_x_m = 2000.0;
  double size_y_m = 2000.0;
  /// Target triangle count; two triangles per grid cell (result within ~1 %).
  std::size_t triangles = 100'000;
  /// Height difference between the lowest and the highest vertex.
  double relief_m = 500.0;
  /// Wavelength of the coarsest noise octave: roughly the spacing of the main ridges.
  double feature_size_m = 1000.0;
  /// Upper limit on octaves; octaves finer than two grid cells are dropped (they would alias).
  int octaves = 8;
  /// Amplitude ratio between successive octaves, in (0, 1).
  double roughness = 0.4;
  /// Largest horizontal displacement of the domain warp that bends the ridges.
  double warp_m = 250.0;
  /// Exponent applied to normalised heights: > 1 widens valleys and sharpens peaks.
  double valley_exponent = 1.3;

  /// Throws vantage::Error (kUsage) naming the first bad field.
  void validate() const;
};

/// A flat plane z = 0 over [0, size_x_m] × [0, size_y_m], as a regular grid of near-square cells.
struct PlaneParams {
  /// Accepted for a uniform interface; a plane has nothing random in it.
  std::uint64_t seed = 1;
  double size_x_m = 400.0;
  double size_y_m = 400.0;
  /// Target triangle count; two triangles per grid cell (result within ~1 %).
  std::size_t triangles = 100'000;

  /// Throws vantage::Error (kUsage) naming the first bad field.
  void validate() const;
};

/// Builds a city. Buildings are closed prisms (shared vertices, outward counter-clockwise
/// triangles: walls vertical, roofs facing up); the ground is one up-facing grid under everything.
/// Validates `params`; also throws kUsage when the buildings alone exceed the triangle target.
/// O(triangles) time and memory.
TriangleMesh make_city(const CityParams& params);

/// Builds fractal mountains as an up-facing heightfield grid with shared vertices. Validates
/// `params`. O(triangles · octaves) time; parallel over rows, deterministic for any thread count.
TriangleMesh make_mountains(const MountainParams& params);

/// Builds a flat up-facing plane grid. Validates `params`. O(triangles).
TriangleMesh make_plane(const PlaneParams& params);

}  // namespace vantage::geometry
