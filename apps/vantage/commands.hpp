#pragma once
// Each subcommand lives in cmd_<name>.cpp and registers itself on the root app here.
#include <CLI/CLI.hpp>

#include <cstddef>
#include <cstdint>
#include <string>

namespace vantage::cli {

void setup_audit(CLI::App& app);
void setup_bench(CLI::App& app);
void setup_report(CLI::App& app);
/// `vantage mesh city|mountains|plane`: procedural meshes (cmd_mesh.cpp).
void setup_mesh(CLI::App& app);
/// `vantage mesh extrude`: prisms from GeoJSON footprints (cmd_mesh_extrude.cpp).
void setup_mesh_extrude(CLI::App& mesh);
/// `vantage plan waypoints|fill-gaps` (cmd_plan.cpp).
void setup_plan(CLI::App& app);

/// Greedy set cover benchmark on synthetic visible sets (bench_setcover.cpp), for `vantage bench`.
struct SetCoverBenchOptions {
  std::size_t candidates = 10'000;
  int raster_side = 1000;  ///< samples = side²
  std::uint64_t seed = 1;
  double target_fraction = 0.99;
};
/// Builds the sets, runs the greedy, prints time, memory and counts to stdout; returns 0.
int run_setcover_bench(const SetCoverBenchOptions& options);

/// `vantage optimize`: altitude refinement against measured coverage (cmd_optimize.cpp).
void setup_optimize(CLI::App& app);
/// Optimizer benchmark (bench_optimize.cpp), for `vantage bench --optimize`: a side × side lattice
/// over the mesh, height_m above the surface; prints optimize time / one audit (target ≤ 20).
struct OptimizeBenchOptions {
  std::string mesh;            ///< e.g. meshes/city_small.obj
  int side = 10;               ///< waypoints per lattice side (100 by default)
  double height_m = 60.0;      ///< input height above the surface
  double resolution_m = 0.0;   ///< target resolution (0 = default)
  double fov_deg = 90.0;
  int repeats = 3;             ///< timed runs of each measurement; medians are reported
  int threads = 0;             ///< 0 = all cores
  std::uint64_t seed = 1;
};
int run_optimize_bench(const OptimizeBenchOptions& options);

/// `vantage bench --dem [FILE]` (bench_dem.cpp): a DEM resampled to size × size cells, its load
/// and build time and memory, and the audit kernel against GDAL's viewshed on the same cameras.
struct DemBenchOptions {
  std::string dem;                    ///< projected DEM to resample; empty = the shared Rainier UTM crop
  int size = 4000;                    ///< cells per side after resampling
  int cameras = 200;                  ///< on a lattice, at a fixed height above the terrain
  double footprint_radius_m = 100.0;  ///< cone radius on flat ground; sets the camera height
  double fov_deg = 60.0;              ///< full cone angle
  int repeats = 3;                    ///< timed runs; medians are reported
  bool json = false;                  ///< one JSON object instead of human lines
};
/// Runs the DEM benchmark and prints its results to stdout. Throws vantage::Error.
void run_dem_bench(const DemBenchOptions& options);


}  // namespace vantage::cli
