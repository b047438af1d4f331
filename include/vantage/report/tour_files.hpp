#pragma once
/// The files of `vantage plan tour`: tour.json, tour.csv (the densified path), tour.png (the path
/// over the coverage of what is flown), compare.csv/compare.md with --compare, and the flight plan
/// of --out-plan (the waypoints and the turns as straight-line waypoints).
#include <chrono>
#include <optional>
#include <string>
#include <vector>

#include "vantage/coverage/audit.hpp"
#include "vantage/coverage/path_sight.hpp"
#include "vantage/coverage/revisit.hpp"
#include "vantage/coverage/target.hpp"
#include "vantage/io/staged_directory.hpp"
#include "vantage/plan/tour/plan_tour.hpp"
#include "vantage/report/tour_json.hpp"
#include "vantage/site/site.hpp"

namespace vantage::report {

struct TourFiles {
  const site::Site* site = nullptr;
  const coverage::Target* target = nullptr;  ///< null: no surface (the map is drawn blank)
  const plan::tour::TourParams* params = nullptr;
  double speed_mps = 0.0;
  double step_m = 0.0;
  const std::vector<Vec3>* waypoints = nullptr;  ///< as given, input order
  /// One planned tour per UAV, and its path (densify(tour, z, step)).
  const std::vector<plan::tour::PlannedTour>* aircraft = nullptr;
  const std::vector<std::vector<plan::tour::PathPoint>>* paths = nullptr;
  const coverage::Audit* audit = nullptr;     ///< of the flown paths, or null
  double along_track_m = 0.0;                 ///< its camera spacing
  double clearance_m = 0.0;                   ///< its unsafe-leg distance
  std::vector<TourComparisonRow> comparison;  ///< --compare
  /// Empty: none. With several UAVs one file per aircraft: NAME-uav1.EXT, NAME-uav2.EXT, …
  std::string out_plan;
  std::optional<io::PlanFormat> plan_format;
  std::vector<std::string> warnings;
  std::chrono::steady_clock::time_point started;
  std::string note;                                         ///< tour.json "note" (why no coverage was audited), empty for none
  std::vector<std::optional<double>> aircraft_coverage;     ///< per UAV: its own path's, when audited
  const coverage::VisibilityOptions* visibility = nullptr;  ///< the audit's camera: coverage.gpkg (none when null)
  /// The line of sight and the return to home along the flown paths (null: not measured), and
  /// those paths (plan/flown_path.hpp), whose legs the map colours by line of sight.
  const coverage::LineOfSight* line_of_sight = nullptr;
  const coverage::ReturnToHome* rth = nullptr;
  const std::vector<coverage::FlownPath>* flown_paths = nullptr;
  bool view3d = true;  ///< write view3d.html (--no-view3d: not)
  const coverage::RevisitResult* revisit =
      nullptr;  ///< the fleet's revisit over `target` (the 3D view's revisit colours), or null
};

/// The comparison row of the planned tours of one method (one per UAV) at speed v: lengths and
/// turns summed, flight time the longest, compute time summed.
TourComparisonRow comparison_row(const std::vector<plan::tour::PlannedTour>& aircraft, double speed_mps);

/// Where --out-plan goes for UAV `uav` (1-based) of `uavs`: the path itself for one UAV.
std::string aircraft_plan_path(const std::string& out_plan, std::size_t uav, std::size_t uavs);

/// Writes the files into `out` (staged) and returns the record written as tour.json.
TourRecord write_tour_files(io::StagedDirectory& out, const TourFiles& files);

/// The comparison as a Markdown table (method, time, length, straight, arcs, turns, sharp turns).
std::string comparison_markdown(const std::vector<TourComparisonRow>& rows);

}  // namespace vantage::report
