#pragma once
// The line-of-sight and return-to-home options of audit, plan tour and plan trajectory (--pilot, --pilot-lonlat, --gcs,
// --gcs-lonlat,
// --los-step, --vlos-max-distance, --radio-frequency, --rth-altitude, --rth), and the run of
// both checks over the plan's route.
#include <CLI/CLI.hpp>

#include <optional>
#include <string>
#include <vector>

#include "vantage/coverage/line_of_sight.hpp"
#include "vantage/coverage/path_sight.hpp"
#include "vantage/coverage/return_to_home.hpp"
#include "vantage/site/plan_source.hpp"
#include "vantage/site/site.hpp"

namespace vantage::cli {

struct SightOptions {
  std::vector<std::string> pilots, pilots_lonlat, gcs, gcs_lonlat;  ///< X,Y[,H] / LON,LAT[,H], repeatable
  coverage::LineOfSightSettings los;
  const CLI::Option* vlos_option = nullptr;  ///< to say whether --vlos-max-distance was given
  std::optional<double> rth_altitude_m;
  std::string rth = "climb-then-return";
  bool any_observer() const { return !pilots.empty() || !pilots_lonlat.empty() || !gcs.empty() || !gcs_lonlat.empty(); }
  /// Throws a usage error naming the option (before any file is read): a malformed position,
  /// --rth-altitude ≤ 0, an unknown --rth, a bad step, distance or frequency.
  void validate() const;
};
void add_sight_options(CLI::App* app, SightOptions& o);

struct SightResults {
  std::optional<coverage::LineOfSight> los;
  std::optional<coverage::ReturnToHome> rth;
};

/// Places the observers on the site and runs what was asked for over `route` (the plan's
/// waypoints in flight order); prints one line each unless quiet. Throws a usage error naming
/// the option for an observer outside the site or below its surface. `heights`: the audit's raster
/// target, whose cells the return-to-home check reuses (coverage/return_to_home.hpp).
SightResults run_sight(const SightOptions& o, const site::Site& site, const site::LoadedPlan& plan,
                       const std::string& home_option, const std::vector<Vec3>& route, bool closed, double clearance_m,
                       bool quiet, const coverage::Target* heights = nullptr);

/// The same along flown paths (a tour's, a trajectory's, each aircraft's), per leg of the plan;
/// `file` names the result file in the warnings.
SightResults run_path_sight(const SightOptions& o, const site::Site& site, const site::LoadedPlan& plan,
                            const std::string& home_option, const std::vector<coverage::FlownPath>& paths, double clearance_m,
                            bool quiet, const std::string& file, const coverage::Target* heights = nullptr);

}  // namespace vantage::cli
