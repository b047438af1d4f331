#pragma once
/// Line of sight along a flight: is the aircraft in the remote pilot's visual line of sight (the
/// straight segment from the eye to the aircraft clear of every surface), within the visual
/// range, and is the radio link's first Fresnel zone clear enough — along every leg, not only at
/// the waypoints. Ground stations check terrain under the waypoints at best; a building or a
/// ridge between the pilot and the middle of a leg goes unnoticed there.
#include <cstddef>
#include <string>
#include <utility>
#include <vector>

#include "vantage/core/types.hpp"
#include "vantage/scene/scene.hpp"

namespace vantage::coverage {

/// A remote pilot's eye, a visual observer's, or a radio antenna (ground control station).
struct Observer {
  Vec3 position = Vec3::Zero();  ///< the eye / antenna, local frame
  double height_m = 1.8;         ///< above the surface under it (for the record)
  std::string label;             ///< "pilot 1", "gcs" …
  std::string source;            ///< the option that placed it ("--pilot 10,20")
};

/// Visual line-of-sight range: CAP 722 (UK CAA, 6th ed. §3.11) "VLOS operations are normally
/// accepted out to a maximum distance of 500 m horizontally and 400 ft vertically from the
/// Remote Pilot". EASA and the FAA set no number; the operator's safety case does.
constexpr double kVlosMaxDistance_m = 500.0;
/// The planning rule for a radio link: at least 60 % of the first Fresnel zone's radius clear of
/// obstacles (ITU-R P.530 and every link-budget tool: the loss is then about 0 dB).
constexpr double kFresnelClearShare = 0.6;

struct LineOfSightSettings {
  double step_m = 1.0;                              ///< samples along each leg at most this far apart
  double vlos_max_distance_m = kVlosMaxDistance_m;  ///< horizontal distance to the nearest observer
  std::string vlos_source = "default: UK CAA CAP 722 (6th ed.) 3.11, 500 m horizontally from the remote pilot";
  std::string radio_source;          ///< where the antennas came from (for the record)
  double radio_frequency_ghz = 2.4;  ///< for the Fresnel zone
  double fresnel_clear_share = kFresnelClearShare;
  /// Distance queries allowed to certify one sample pair's sweep (0 = no certification).
  std::size_t certify_queries = 48;
  /// Throws a usage error naming --los-step, --vlos-max-distance or --radio-frequency.
  void validate() const;
};

/// A stretch of a leg, metres from its start.
using Stretch = std::pair<double, double>;

struct LegSight {
  std::size_t from = 0, to = 0;  ///< waypoint indices
  double length_m = 0.0;
  std::size_t samples = 0;  ///< aircraft positions checked (ends included)
  /// Share of the leg's length in some observer's line of sight. Sampled every step; where two
  /// neighbouring samples disagree the boundary is found by bisection to 1 cm.
  double los_share = 1.0;
  double los_lost_m = 0.0;
  std::vector<Stretch> lost;  ///< out of every observer's sight
  /// Share of the length between two samples in sight whose whole sweep (the triangle from the
  /// eye to both) is certified clear by a 1-Lipschitz distance bound: nothing, however thin, hides
  /// the aircraft there. The rest is in sight at the samples only.
  double los_certified_share = 0.0;
  double max_distance_m = 0.0;  ///< largest horizontal distance to the nearest observer
  double beyond_vlos_m = 0.0;   ///< length farther than LineOfSightSettings::vlos_max_distance_m from every observer
  std::vector<Stretch> beyond_vlos;
  /// Share of the leg whose radio link to some antenna has ≥ fresnel_clear_share of its first
  /// Fresnel zone clear (by pieces between samples: a piece counts half when one end is clear).
  double fresnel_share = 1.0;
  std::vector<Stretch> fresnel_blocked;
};

struct LineOfSight {
  std::vector<Observer> pilots;  ///< visual observers (the remote pilot first)
  std::vector<Observer> radios;  ///< the antennas the Fresnel zone is checked from
  LineOfSightSettings settings;
  std::vector<LegSight> legs;
  std::size_t legs_with_loss = 0;
  double lost_length_m = 0.0, length_m = 0.0;
  double max_distance_m = 0.0;
  double beyond_vlos_m = 0.0;
  std::size_t legs_beyond_vlos = 0;
  double fresnel_share = 1.0;    ///< over the whole route, length-weighted
  double certified_share = 0.0;  ///< length-weighted los_certified_share
  std::size_t rays = 0, distance_queries = 0;
  double seconds = 0.0;
};

/// The line of sight along the route (legs between consecutive waypoints, and last → first
/// when `closed`) from `pilots` (visual) and `radios` (Fresnel). Either list may be empty (its
/// checks are then skipped: shares 1). Parallel over legs; identical results on any thread
/// count. Cost: per sample one occlusion ray per observer until one sees it, the certification's
/// distance queries, and one Fresnel check per antenna.
LineOfSight line_of_sight(const scene::Scene& scene, const std::vector<Vec3>& waypoints, bool closed,
                          const std::vector<Observer>& pilots, const std::vector<Observer>& radios,
                          const LineOfSightSettings& settings);

/// Adds the totals of `los` (length, lost length, legs with loss, largest distance, beyond VLOS,
/// length-weighted Fresnel and certified shares) from its legs, in leg order. O(legs).
void sum_legs(LineOfSight& los);

/// The first Fresnel zone's radius at distances d1, d2 from the two ends: sqrt(λ·d1·d2/(d1+d2)).
double fresnel_radius_m(double wavelength_m, double d1_m, double d2_m);
/// Wavelength of a frequency in GHz, metres (c / f).
double wavelength_m(double frequency_ghz);

struct FresnelCheck {
  bool clear = false;         ///< every point of the link has ≥ share·r1 to the nearest surface (certified)
  bool blocked_line = false;  ///< the straight link itself hits a surface
  double worst_ratio = 0.0;   ///< least (distance to the surface) / r1 found at a sample (≥ share when clear)
  std::size_t queries = 0;
};

/// Is at least `share` of the first Fresnel zone clear along the link a → b? The distance to the
/// surfaces is 1-Lipschitz and r1 is concave along the link, so an interval whose two end
/// distances minus its length exceed twice the interval's largest share·r1 is certified; others
/// are split down to 1 mm (then counted as not clear). Single-threaded; deterministic.
FresnelCheck fresnel_check(const scene::Scene& scene, const Vec3& a, const Vec3& b, double wavelength_m,
                           double share = kFresnelClearShare);

/// Places an observer `height_m` above the top surface at (x, y). Throws a usage error naming
/// `option` when there is no surface there (outside the site) or `height_m` is not positive.
Observer observer_at(const scene::Scene& scene, double x, double y, double height_m, const std::string& label,
                     const std::string& option);

}  // namespace vantage::coverage
