#pragma once
/// "Unreachable or missed?": for every sample a plan did not see, whether any viewpoint in the
/// flyable space has a clear line to it (issue 27, item 4).
///
/// A sample is tested along `rays` directions in the cone of `max_incidence_deg` around its
/// normal: a fixed stratified set (a Fibonacci spiral from the normal to the limit, about equal
/// solid angle per direction), turned
/// about the normal by an angle hashed from the sample's key and the seed, so a sample gets the
/// same directions in any band, chunk or thread. A direction counts when the ray from the sample
/// (lifted 1 cm along the normal) reaches `dmax_m` unblocked and its end is at least `zmin_m`
/// above the surface below it (nothing within zmin_m straight down). `unreachable` = no direction
/// counts (under overhangs and bridges, in deep slots); `missed` = one does: a camera there would
/// see it, this plan did not put one.
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "vantage/core/exact_sum.hpp"
#include "vantage/coverage/target.hpp"
#include "vantage/coverage/visibility.hpp"
#include "vantage/scene/scene.hpp"

namespace vantage::coverage {

/// What the test says of one sample.
enum class Reach : std::uint8_t { kSeen = 0, kMissed = 1, kUnreachable = 2 };

/// "seen", "missed" or "unreachable" (samples.csv's `reach`).
const char* reach_name(Reach r);

struct ReachabilityOptions {
  int rays = 64;                    ///< directions per unseen sample (--reach-rays)
  std::uint64_t seed = 1;           ///< turns the direction set per sample
  double dmax_m = 0.0;              ///< the reconstruction's d_max: the farthest a viewpoint may be
  double zmin_m = 4.0;              ///< a viewpoint's least height above the surface below it (the paper's H_min)
  double max_incidence_deg = 75.0;  ///< a viewpoint's greatest angle off the sample's normal
  /// Throws a usage error naming the parameter out of range (`reach_rays` ≥ 1, `reach_zmin` ≥ 0,
  /// `reach_incidence` in (0, 90], `recon_dmax` > 0).
  void validate() const;
};

/// The unit directions of one sample: options.rays directions within max_incidence_deg of `n`,
/// turned by the hash of (key, seed). Deterministic. O(rays).
std::vector<Vec3> reach_directions(const Vec3& n, std::uint64_t key, const ReachabilityOptions& options);

/// The areas of a whole target (every band added).
struct Reachability {
  ReachabilityOptions options;
  double unseen_area_m2 = 0.0;
  double unreachable_area_m2 = 0.0;
  double missed_area_m2 = 0.0;  ///< unseen_area_m2 = unreachable + missed (exact sums)
  std::size_t unseen_samples = 0, unreachable_samples = 0;
  std::uint64_t rays_traced = 0;  ///< occlusion rays: the directions and the height checks of their ends
};

/// Classifies the samples of a target band by band (one call for an untiled target), in any
/// order of bands: a sample's class depends only on its own directions, and the areas are exact
/// sums, so a tiled target gives the untiled result bit for bit, on any thread count.
class ReachabilityAccumulator {
 public:
  /// `options` validated.
  explicit ReachabilityAccumulator(const ReachabilityOptions& options);
  /// The class of each sample of `band`; `seen[s]` says whether the plan saw sample s (size
  /// band.size()). Parallel over samples; O(unseen · rays) occlusion rays in packets of 16,
  /// stopping at a sample's first counting direction.
  /// `record`, when set, gets every packet traced (as it was before the trace) for the
  /// benchmark's bare-Embree comparison, chunk by chunk.
  std::vector<Reach> add(const scene::Scene& scene, const Target& band, const std::vector<std::uint8_t>& seen,
                         RecordedRays* record = nullptr);
  /// add() with the plan's camera counts per sample (seen = count > 0).
  std::vector<Reach> add(const scene::Scene& scene, const Target& band, std::span<const std::uint32_t> count);
  /// The areas of every band added.
  Reachability result() const;

 private:
  ReachabilityOptions options_;
  ExactSum unreachable_, missed_;
  std::size_t unseen_samples_ = 0, unreachable_samples_ = 0;
  std::uint64_t rays_ = 0;
};

/// The key a sample's directions are hashed from: its cell of the whole raster (the same in a
/// band and in the untiled target), or its index in a target that is not a raster.
std::uint64_t reach_key(const Target& target, std::size_t sample);

}  // namespace vantage::coverage
