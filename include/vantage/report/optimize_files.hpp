#pragma once
/// The files of `vantage optimize`: optimized.csv, the optimized plan in the input's format,
/// before.png / after.png (coverage), gsd_before.png / gsd_after.png (best GSD, one colour scale)
/// and optimize.json.
#include <chrono>
#include <string>

#include "vantage/io/staged_directory.hpp"
#include "vantage/optimize/altitude_study.hpp"
#include "vantage/report/optimize_json.hpp"
#include "vantage/site/plan_source.hpp"
#include "vantage/site/site.hpp"

namespace vantage::report {

struct OptimizeFiles {
  const site::Site* site = nullptr;
  const site::LoadedPlan* plan = nullptr;
  const coverage::Target* target = nullptr;
  const optimize::AltitudeConstraints* constraints = nullptr;
  const optimize::AltitudeStudy* study = nullptr;
  OptimizeContext context;  ///< total_seconds is filled in from `started`
  bool hillshade = false;
  std::chrono::steady_clock::time_point started;
  const coverage::VisibilityOptions* visibility = nullptr;  ///< the study's camera: coverage.gpkg (none when null)
  bool view3d = true;                                       ///< write view3d.html (--no-view3d: not)
};

/// Writes the files into `out` (staged). Returns the name of the optimized flight plan
/// ("optimized.plan", "optimized_plan.csv" for Litchi …), empty when the input was a CSV.
std::string write_optimize_files(io::StagedDirectory& out, const OptimizeFiles& files);

}  // namespace vantage::report
