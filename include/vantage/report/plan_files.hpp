#pragma once
/// The files of `vantage plan waypoints` (waypoints.csv, waypoints.json, coverage.png, the
/// flight plan) and of `vantage plan fill-gaps` (waypoints.csv, fill_gaps.json, coverage.png,
/// the plan in its own format).
#include <chrono>
#include <optional>
#include <string>
#include <vector>

#include "vantage/coverage/target.hpp"
#include "vantage/coverage/visibility.hpp"
#include "vantage/io/staged_directory.hpp"
#include "vantage/plan/fill_gaps.hpp"
#include "vantage/plan/waypoint_planning.hpp"
#include "vantage/report/fill_gaps_json.hpp"
#include "vantage/report/waypoints_json.hpp"
#include "vantage/site/plan_source.hpp"
#include "vantage/site/site.hpp"

namespace vantage::report {

struct WaypointsFiles {
  const site::Site* site = nullptr;
  const coverage::Target* target = nullptr;
  const coverage::VisibilityOptions* visibility = nullptr;
  const plan::WaypointPlanningParams* params = nullptr;
  const plan::PlannedWaypoints* planned = nullptr;
  std::string out_plan;                       ///< a flight plan to write too (empty = none)
  std::optional<io::PlanFormat> plan_format;  ///< its format (site::out_plan_format)
  std::chrono::steady_clock::time_point started;
  bool view3d = true;  ///< write view3d.html (--no-view3d: not)
};

/// Writes the files into `out` (staged) and returns the record written as waypoints.json.
WaypointsRecord write_waypoints_files(io::StagedDirectory& out, const WaypointsFiles& files);

struct FillGapsFiles {
  const site::Site* site = nullptr;
  const coverage::Target* target = nullptr;
  const coverage::VisibilityOptions* visibility = nullptr;
  const site::LoadedPlan* plan = nullptr;  ///< the plan that was extended
  const plan::FillGapsResult* result = nullptr;
  const coverage::CoverageResult* audit = nullptr;  ///< of result->route
  double audited_coverage = 0.0;
  double target_coverage = 0.0;
  bool closed = false;
  std::chrono::steady_clock::time_point started;
  bool view3d = true;  ///< write view3d.html (--no-view3d: not)
};

/// --objective reconstructability's figures for fill_gaps.json (FillGapsRecord's recon_* keys).
struct FillGapsRecon {
  double target = 0.0, dmax_m = 0.0, share_before = 0.0, share = 0.0;
  std::string status;
};

/// Writes the files into `out` (staged) and returns the record written as fill_gaps.json; the
/// plan, when the input was a flight plan, goes under its own file name.
/// With `recon`, the record says objective "reconstructability" and carries its figures.
FillGapsRecord write_fill_gaps_files(io::StagedDirectory& out, const FillGapsFiles& files, const FillGapsRecon* recon = nullptr);

}  // namespace vantage::report
