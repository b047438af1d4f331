#pragma once
/// What the visibility kernel measures, per sample and per camera.
#include <cstdint>
#include <limits>
#include <vector>

#include "vantage/core/default_init_vector.hpp"
#include "vantage/core/exact_sum.hpp"

namespace vantage::coverage {

constexpr std::uint32_t kNoCamera = std::numeric_limits<std::uint32_t>::max();

/// The per-sample arrays: the kernel writes every element, so they are not zeroed first (see
/// core/default_init_vector.hpp); whoever else builds one gives it values (assign(n, v)).
template <class T>
using PerSample = DefaultInitVector<T>;

struct CoverageResult {
  PerSample<std::uint32_t> count;             ///< per sample: number of cameras that see it
  PerSample<float> best_gsd_cm;               ///< per sample: finest GSD among cameras that see it (inf if unseen or no optics)
  PerSample<float> best_range_m;              ///< per sample: shortest slant range among cameras that see it (inf if unseen)
  PerSample<std::uint32_t> first_camera;      ///< per sample: lowest camera index that sees it (kNoCamera if unseen)
  std::vector<std::uint64_t> camera_seen;     ///< per camera: samples it sees
  std::vector<std::uint64_t> camera_unique;   ///< per camera: samples only it sees
  std::vector<double> camera_seen_area_m2;    ///< per camera: area it sees
  std::vector<double> camera_unique_area_m2;  ///< per camera: area only it sees
  /// camera_seen_area_m2 and camera_unique_area_m2 as exact sums, for adding the results of the
  /// tiles of one target (coverage/tiled_audit.hpp) without a rounding that depends on the tiling.
  std::vector<ExactSum> camera_seen_area_sum, camera_unique_area_sum;
  std::uint64_t rays_cast = 0;              ///< occlusion rays traced
  std::uint64_t footprint_pairs = 0;        ///< (sample, camera) pairs inside footprint bounds (visited)
  std::uint64_t cameras_below_surface = 0;  ///< cameras under the surface (they see nothing)
};

}  // namespace vantage::coverage
