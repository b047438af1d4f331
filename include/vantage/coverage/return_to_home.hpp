#pragma once
/// Return to home (RTL / RTH) from anywhere on the route: where would the autopilot's way home
/// pass too close to a building or a ridge? ArduPilot's RTL and PX4's Return both default to
/// climb-then-return: climb to the return altitude where the aircraft is (or keep the current
/// altitude when it is higher), fly straight home at that altitude, descend over home.
#include <cstddef>
#include <string>
#include <vector>

#include "vantage/core/types.hpp"
#include "vantage/coverage/target.hpp"
#include "vantage/scene/scene.hpp"

namespace vantage::coverage {

enum class RthBehaviour {
  kClimbThenReturn,  ///< ArduPilot RTL (RTL_ALT, RTL_CLIMB_MIN 0) and PX4 Return (RTL_RETURN_ALT)
};
/// "climb-then-return"; parse_rth_behaviour throws a usage error naming --rth otherwise.
const char* rth_behaviour_name(RthBehaviour b);
RthBehaviour parse_rth_behaviour(const std::string& name);

struct RthSettings {
  double altitude_m = 0.0;  ///< the return altitude above home (RTL_ALT); > 0
  RthBehaviour behaviour = RthBehaviour::kClimbThenReturn;
  double clearance_m = 5.0;  ///< least distance to any surface the way home must keep
  double step_m = 1.0;       ///< return checked from route samples at most this far apart
  /// Cell of the surface raster the way home is checked on, metres (0 = about the step, at most
  /// 4 M cells over the route's and home's box).
  double cell_m = 0.0;
  /// First bound the way home by the highest surface within the clearance's square plus the
  /// clearance (a flat dilation, cheap): from where the aircraft flies above that bound all the
  /// way home, the exact raised cells are not needed and not computed. The results are the same
  /// either way (false: every cell raised, as before; for the benchmark and the tests).
  bool height_bound = true;
  /// Throws a usage error naming --rth-altitude or --clearance.
  void validate() const;
};

/// One point of the route the return was checked from.
struct RthSample {
  Vec3 at = Vec3::Zero();
  std::size_t leg = 0;         ///< index of the leg it lies on
  double return_z = 0.0;       ///< the altitude it flies home at: max(at.z, home.z + altitude_m)
  double required_z = 0.0;     ///< least altitude whose straight way home keeps the clearance
  bool climb_blocked = false;  ///< something above the aircraft stops the climb
  bool unsafe = false;
  /// The return altitude above home that would be safe from here: required_z − home.z, or 0
  /// when the aircraft is high enough to fly home at its own altitude.
  double safe_rth_altitude_m = 0.0;
};

struct ReturnToHome {
  Vec3 home = Vec3::Zero();
  std::string home_source;  ///< where home came from (the plan's, --home, the first waypoint's ground)
  RthSettings settings;
  double cell_m = 0.0;  ///< raster cell actually used
  std::size_t samples = 0, unsafe_samples = 0;
  double unsafe_share = 0.0;  ///< share of the route's length from which the return is unsafe
  RthSample worst;            ///< the sample needing the highest return altitude
  /// The plan's minimum safe RTH altitude: the return from every sample clears at it.
  double min_safe_rth_altitude_m = 0.0;
  double seconds = 0.0;
  double raster_seconds = 0.0;    ///< of which sampling and raising the surface raster
  std::vector<RthSample> unsafe;  ///< the unsafe samples (at most kMaxListed, in route order)
  static constexpr std::size_t kMaxListed = 200;
};

/// The way home from samples along the route (legs as in leg_clearances, every settings.step_m).
/// The straight way home is checked against the top surface sampled on a raster of `cell_m`
/// cells, each cell raised by the clearance (a disc of that radius): the required altitude is the
/// highest raised cell the line crosses (so a flat roof of height z needs z + clearance). The
/// climb is one occlusion ray. Parallel; identical results on any thread count.
/// `heights`: a raster target over the same scene (the audit's, built by sampling.hpp): its cells
/// and their top-surface heights are reused (the raster then has its cells, whatever cell_m
/// says), and only the cells off it are traced. Cost: a vertical ray per cell not reused, a
/// pass per cell of the clearance disc over the raster, and a walk over the cells to home per sample.
ReturnToHome return_to_home(const scene::Scene& scene, const std::vector<Vec3>& waypoints, bool closed, const Vec3& home,
                            const RthSettings& settings, const Target* heights = nullptr);

}  // namespace vantage::coverage
