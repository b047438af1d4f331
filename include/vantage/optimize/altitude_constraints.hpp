#pragma once
/// The constraints of the altitude problem for waypoints whose x, y are fixed: the altitude range
/// of eq. 2, the surface clearance c2 and the pairwise separation c1 of eq. 4.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "vantage/core/types.hpp"
#include "vantage/optimize/altitude_params.hpp"
#include "vantage/scene/scene.hpp"

namespace vantage::optimize {

/// A closed interval of local z (m), lo ≤ hi.
struct ZInterval {
  double lo = 0.0;
  double hi = 0.0;
};

/// One broken constraint of a plan.
struct Violation {
  enum class Kind { kBelowMin, kAboveMax, kClearance, kSeparation };
  Kind kind = Kind::kBelowMin;
  std::size_t waypoint = 0;
  std::optional<std::size_t> other;  ///< the second waypoint of a separation violation
  double value_m = 0.0;              ///< the height, clearance or distance found
  double limit_m = 0.0;              ///< the bound it breaks
  /// One line, e.g. "waypoint 3: clearance 2.41 m < 5 m (--clearance)".
  std::string message() const;
};

class AltitudeConstraints {
 public:
  /// Surface under each waypoint, its z range and the clearance-feasible part of it, and the
  /// pairs of waypoints closer than c1 in XY. Cost: one top-surface query and a few clearance
  /// queries per waypoint (the clearance is 1-Lipschitz in z, so each query clears or rules out a
  /// whole stretch), O(n log n) for the pairs. `scene` must outlive the object.
  /// Throws vantage::Error naming the waypoint (0-based index, as in audit reports): kInput when
  /// a waypoint has no surface under it (heights above the surface need one; --absolute does
  /// not) or when no altitude in its range keeps the clearance; kUsage for invalid params.
  AltitudeConstraints(const scene::Scene& scene, std::vector<Vec2> xy, const AltitudeParams& params);

  std::size_t size() const { return xy_.size(); }
  const AltitudeParams& params() const { return params_; }
  const scene::Scene& scene() const { return *scene_; }
  const Vec2& xy(std::size_t i) const { return xy_[i]; }
  /// Top surface under waypoint i (local z, m); with --absolute and no surface there, the lowest
  /// z of the scene.
  double surface_z(std::size_t i) const { return surface_z_[i]; }
  /// The eq. 2 range of waypoint i as local z (m).
  double lo_z(std::size_t i) const { return lo_z_[i]; }
  double hi_z(std::size_t i) const { return hi_z_[i]; }
  /// The parts of [lo_z, hi_z] that keep the clearance (with a 1 cm margin for float queries and
  /// millimetre output), ascending and disjoint; never empty.
  const std::vector<ZInterval>& clearance_feasible(std::size_t i) const { return feasible_[i]; }

  /// Two waypoints whose XY distance is below c1: they keep the separation iff |z_i − z_j| ≥ min_dz_m.
  struct ClosePair {
    std::uint32_t i = 0, j = 0;
    double min_dz_m = 0.0;
  };
  const std::vector<ClosePair>& close_pairs() const { return pairs_; }
  /// Indices into close_pairs() that involve waypoint i.
  const std::vector<std::uint32_t>& pairs_of(std::size_t i) const { return pairs_of_[i]; }

  /// The z values waypoint i may take while the others stay at `z`: the clearance-feasible
  /// intervals minus the separation exclusions, trimmed to whole millimetres. May be empty.
  std::vector<ZInterval> allowed(std::size_t i, const std::vector<double>& z) const;

  /// Height of z above the surface under waypoint i (m).
  double height_above_surface(std::size_t i, double z) const { return z - surface_z_[i]; }

  /// Every constraint `z` breaks, checked afresh (scene clearance queries, exact distances, no
  /// margins). O(n · clearance query + pairs).
  std::vector<Violation> check(const std::vector<double>& z) const;

 private:
  const scene::Scene* scene_;
  AltitudeParams params_;
  std::vector<Vec2> xy_;
  std::vector<double> surface_z_, lo_z_, hi_z_;
  std::vector<std::vector<ZInterval>> feasible_;
  std::vector<ClosePair> pairs_;
  std::vector<std::vector<std::uint32_t>> pairs_of_;
};

}  // namespace vantage::optimize
