#pragma once
/// The files of `vantage plan tour`: tour.json, tour.csv (the densified path), tour.png (the path
/// over the coverage of what is flown), compare.csv/compare.md with --compare, and the flight plan
/// of --out-plan (the waypoints and the turns as straight-line waypoints).
#include <chrono>
#include <optional>
#include <string>
#include <vector>

#include "vantage/coverage/audit.hpp"
#include "vantage/coverage/target.hpp"
#include "vantage/io/staged_directory.hpp"
#include "vantage/plan/tour/plan_tour.hpp"
#include "vantage/report/tour_json.hpp"
#include "vantage/site/site.hpp"

namespace vantage::report {

struct TourFiles {
  const site::Site* site = nullptr;
  const coverage::Target* target = nullptr;
  const plan::tour::TourParams* params = nullptr;
  double speed_mps = 0.0;
  double step_m = 0.0;
  const std::vector<Vec3>* waypoints = nullptr;  ///< as given, input order
  const plan::tour::PlannedTour* planned = nullptr;
  const std::vector<plan::tour::PathPoint>* path = nullptr;  ///< densify(tour, z, step)
  const coverage::Audit* audit = nullptr;                      ///< of the flown path, or null
  double along_track_m = 0.0;                                  ///< its camera spacing
  double clearance_m = 0.0;                                    ///< its unsafe-leg distance
  std::vector<TourComparisonRow> comparison;                   ///< --compare
  std::string out_plan;                                        ///< empty: none
  std::optional<io::PlanFormat> plan_format;
  std::vector<std::string> warnings;
  std::chrono::steady_clock::time_point started;
};

/// The comparison row of a planned tour at speed v.
TourComparisonRow comparison_row(const plan::tour::PlannedTour& planned, double speed_mps);

/// Writes the files into `out` (staged) and returns the record written as tour.json.
TourRecord write_tour_files(io::StagedDirectory& out, const TourFiles& files);

/// The comparison as a Markdown table (method, time, length, straight, arcs, turns, sharp turns).
std::string comparison_markdown(const std::vector<TourComparisonRow>& rows);

}  // namespace vantage::report
