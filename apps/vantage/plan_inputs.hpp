#pragma once
// The flight-plan side of a command: --waypoints or --plan, the georeference (--crs/--origin,
// a mesh sidecar, or the DEM's CRS) and --out-plan.
#include <CLI/CLI.hpp>

#include <optional>
#include <string>
#include <vector>

#include "common_options.hpp"
#include "vantage/io/flight_plan.hpp"
#include "vantage/io/georeference.hpp"
#include "vantage/io/plan_resolve.hpp"

namespace vantage::cli {

struct PlanInputs {
  std::string waypoints;
  std::string plan;
  std::string crs;
  std::vector<double> origin;  // E,N[,U]
  std::string kml_relative = "auto";
};

struct LoadedPlan {
  std::vector<Waypoint> waypoints;
  std::optional<io::FlightPlan> plan;  ///< when read from --plan (the template for --out-plan)
  io::ResolveReport report;
  std::string source;  ///< the file
};

/// Adds --waypoints and --plan (one of them required at run time), --crs, --origin, --kml-relative.
void add_plan_options(CLI::App* app, PlanInputs& in);
/// Adds --crs/--origin only (for commands without a plan input).
void add_georef_options(CLI::App* app, PlanInputs& in);

/// The georeference of the inputs: --crs/--origin, else the first mesh's sidecar, else the
/// DEM's CRS; nullopt when none is known.
std::optional<io::Georeference> resolve_georeference(const PlanInputs& in, const SceneInputs& scene, const SceneLoad& loaded);

/// The surface height under (x, y) in the scene (nullopt off the surface).
io::SurfaceQuery surface_query(const scene::Scene& scene);

/// Reads --waypoints or --plan and resolves every altitude to the local frame.
LoadedPlan load_plan(const PlanInputs& in, const io::Georeference* georef, const scene::Scene& scene);

/// Writes `waypoints` as a plan file; the format comes from the extension; `loaded.plan` (when
/// the input was a plan) is the template whose other items pass through unchanged.
void write_plan(const std::string& path, const std::vector<Waypoint>& waypoints, const LoadedPlan& loaded,
                const io::Georeference* georef, const scene::Scene& scene);

}  // namespace vantage::cli
