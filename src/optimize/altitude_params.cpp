#include "vantage/optimize/altitude_params.hpp"

#include <fmt/format.h>

#include <cmath>
#include <cstdio>
#include <string>

#include "vantage/core/error.hpp"

namespace vantage::optimize {

namespace {
std::string num(double v) { return fmt::format("{:g}", v); }
}  // namespace

std::string_view objective_name(Objective o) {
  switch (o) {
    case Objective::kGsdMean: return "gsd-mean";
    case Objective::kGsdP95: return "gsd-p95";
    case Objective::kHeightMean: return "height-mean";
    case Objective::kReconP05: return "recon-p05";
  }
  return "unknown";
}

Objective parse_objective(std::string_view name) {
  for (Objective o : {Objective::kGsdMean, Objective::kGsdP95, Objective::kHeightMean, Objective::kReconP05})
    if (name == objective_name(o)) return o;
  throw_usage_error("`objective` must be gsd-mean, gsd-p95, height-mean or recon-p05 (got \"" + std::string(name) + "\")");
}

void AltitudeParams::validate() const {
  if (!std::isfinite(zmin_m)) throw_usage_error("`zmin_m` must be a finite number of metres");
  if (!std::isfinite(zmax_m)) throw_usage_error("`zmax_m` must be a finite number of metres");
  if (zmin_m > zmax_m) throw_usage_error("`zmin_m` (" + num(zmin_m) + " m) is above `zmax_m` (" + num(zmax_m) + " m)");
  // Eq. 2 asks 0 < Zmin: a camera on the surface sees nothing and is not safe.
  if (!absolute && !(zmin_m > 0.0))
    throw_usage_error("`zmin_m` must be positive (metres above the surface); use `absolute` for local z");
  if (!(clearance_m >= 0.0 && std::isfinite(clearance_m)))
    throw_usage_error("`clearance_m` must be a non-negative number of metres (got " + num(clearance_m) + ")");
  if (!(separation_m >= 0.0 && std::isfinite(separation_m)))
    throw_usage_error("`separation_m` must be a non-negative number of metres (got " + num(separation_m) + ")");
  if (target_coverage && !(*target_coverage > 0.0 && *target_coverage <= 1.0))
    throw_usage_error("`target_coverage` must be in (0, 1] (a fraction of the target area)");
  if (max_gsd_ratio && !(*max_gsd_ratio >= 1.0 && std::isfinite(*max_gsd_ratio)))
    throw_usage_error("`max_gsd_ratio` must be at least 1");
  if (!(coverage_tolerance >= 0.0 && coverage_tolerance < 1.0)) throw_usage_error("`coverage_tolerance` must be in [0, 1)");
  if (!(height_tolerance_m > 0.0 && std::isfinite(height_tolerance_m)))
    throw_usage_error("`height_tolerance` must be a positive number of metres");
  if (!(max_seconds >= 0.0)) throw_usage_error("`max_seconds` must be 0 (no limit) or positive");
  if (!(relief_c_m >= 0.0 && std::isfinite(relief_c_m)))
    throw_usage_error("`relief_c_m` must be a non-negative number of metres (got " + num(relief_c_m) + ")");
  if (max_sweeps < 1) throw_usage_error("`max_sweeps` must be at least 1");
  if (!(recon_dmax_m >= 0.0 && std::isfinite(recon_dmax_m)))
    throw_usage_error("`recon_dmax` must be positive metres (or 0 for the default)");
}

}  // namespace vantage::optimize
