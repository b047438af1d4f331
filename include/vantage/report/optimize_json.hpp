#pragma once
/// optimize.json, the result of `vantage optimize`: its one writer (from the library's study)
/// and its one reader (the figures `vantage report` shows). Keys in the README.
#include <cmath>
#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "vantage/optimize/altitude_params.hpp"
#include "vantage/optimize/altitude_study.hpp"

namespace vantage::report {

/// What the command knew besides the study.
struct OptimizeContext {
  std::vector<std::string> inputs;  ///< surface files and the plan
  optimize::AltitudeParams params;
  double fov_deg = 90.0;
  double resolution_m = 0.0;
  std::size_t samples = 0;
  double max_gsd_cm = INFINITY;  ///< --max-gsd: coverage counted at this GSD or finer (inf: off)
  int threads = 0;
  double total_seconds = 0.0;
};

/// Writes optimize.json, atomically. Throws kIo naming the file.
void write_optimize_json(const std::string& path, const optimize::AltitudeStudy& study,
                         const optimize::AltitudeConstraints& constraints, const OptimizeContext& context);

/// The seen samples' best GSD (cm) of one plan: optimize.json's `gsd_cm` object.
struct GsdFigures {
  double mean = 0.0, p50 = 0.0, p95 = 0.0, max = 0.0;
};

/// One plan's figures (before, after, a baseline).
struct PlanFigures {
  double coverage = 0.0, covered_area_m2 = 0.0;
  double mean_height_above_surface_m = 0.0, max_height_above_surface_m = 0.0;
  double mean_gsd_cm = 0.0, gsd_ratio = 0.0;  ///< gsd_ratio: worst over best of the seen samples' best GSD
  std::size_t constraint_violations = 0;
  GsdFigures gsd_cm;
};

/// The figures optimize.json holds for an evaluated plan.
PlanFigures plan_figures(const optimize::PlanEvaluation& e);

/// One waypoint of optimize.json: where it is, its z and height above the surface before and
/// after, and the baselines' z.
struct OptimizeWaypointRow {
  std::size_t index = 0;
  double x = 0.0, y = 0.0, surface_z = 0.0;
  double z_before = 0.0, z_after = 0.0, height_before_m = 0.0, height_after_m = 0.0;
  double z_uniform = 0.0, z_paper_rule = 0.0;
  std::size_t paper_rule_line = 0;  ///< the line of the paper's rule that decided (11, 13 or 15)
};

struct OptimizeSummary {
  std::string status;
  std::string objective;  ///< "gsd-mean", "gsd-p95", "height-mean" (empty in files before issue 10)
  PlanFigures before, after;
  std::vector<std::pair<std::string, PlanFigures>> baselines;  ///< "uniform", "paper_rule"
  std::uint64_t evaluations = 0;
  double seconds = 0.0;
  std::optional<double> target_coverage;  ///< parameters.target_coverage
  std::vector<OptimizeWaypointRow> waypoints;
};

/// Reads the summary of an optimize.json; absent keys keep their defaults; a malformed file or
/// a key of the wrong type is a kInput error naming the file.
OptimizeSummary read_optimize_json(const std::string& path);

}  // namespace vantage::report
