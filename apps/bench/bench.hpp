#pragma once
// `vantage bench`: the benchmarks of the visibility kernel, a DEM against GDAL's viewshed, the
// altitude optimizer, the greedy set cover and the fixed-wing tours. One subcommand, one mode per run; each mode has an
// Options struct and a run function in its own file, and bench_command.cpp wires them to CLI11.
#include <CLI/CLI.hpp>

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace vantage::bench {

/// Registers `vantage bench` and its options on `app` (bench_command.cpp).
void setup_bench(CLI::App& app);

/// The default mode (kernel_bench.cpp): the visibility kernel against a bare Embree loop over the
/// same rays, on procedural scenes generated one at a time and on mesh files.
struct KernelBenchOptions {
  std::vector<std::string> scenes = {"mountains", "city"};  ///< procedural scenes; "none" runs none
  std::vector<std::string> meshes;                          ///< mesh files, cameras 60 m above the surface
  std::size_t mountain_triangles = 2'000'000;
  std::size_t city_triangles = 120'000;
  int cameras_per_side = 10;      ///< lattice of n × n cameras
  double samples_millions = 1.0;  ///< target samples over the scene's XY bounds
  int repeats = 11;               ///< timed runs; medians are reported
  bool json = false;              ///< one JSON object per scene instead of human lines
  bool scaling = true;            ///< also time the kernel on one thread
};
/// Runs the scenes one after the other and prints one result each to stdout. Throws vantage::Error.
void run_kernel_bench(const KernelBenchOptions& options);

/// `vantage bench --frustum [MESH]` (frustum_bench.cpp): oblique frustum cameras on a 3D surface
/// target against a bare Embree loop over the same rays (issue 14's benchmark).
struct FrustumBenchOptions {
  std::string mesh = "meshes/city_small.obj";
  double resolution_m = 0.5;  ///< surface sample spacing
  int cameras = 400;          ///< on a square lattice
  double agl_m = 60.0;        ///< above the top surface under each camera
  double pitch_deg = -45.0;   ///< gimbal pitch; headings cycle north, east, south, west
  int repeats = 5;
  bool json = false;
};
/// Runs the frustum benchmark and prints its result to stdout. Throws vantage::Error.
void run_frustum_bench(const FrustumBenchOptions& options);

/// `vantage bench --recon [MESH]` (recon_bench.cpp): a nadir survey at 80/70 % overlap audited
/// with and without the reconstructability pass in one run (issue 27: extra cost ≤ 1×).
struct ReconBenchOptions {
  std::string mesh = "meshes/city_small.obj";
  double resolution_m = 0.0;  ///< 0 = the library's default (about 250 000 cells)
  double agl_m = 60.0;        ///< above the scene's lowest point
  int repeats = 5;
  bool json = false;
};
/// Runs the reconstructability benchmark and prints its result to stdout. Throws vantage::Error.
void run_recon_bench(const ReconBenchOptions& options);

/// `vantage bench --reach [MESH]` (reach_bench.cpp): the unreachable-vs-missed hemisphere test
/// over every raster sample against bare Embree on the same packets, in one run (rays/s).
struct ReachBenchOptions {
  std::string mesh = "meshes/city_small.obj";
  double resolution_m = 0.0;  ///< 0 = the library's default (about 250 000 cells)
  double dmax_m = 120.0;      ///< twice a 60 m survey's height (the default d_max of such a survey)
  int rays = 64;
  int repeats = 5;
  bool json = false;
};
/// Runs the reachability benchmark and prints its result to stdout. Throws vantage::Error.
void run_reach_bench(const ReachBenchOptions& options);

/// `vantage bench --tiles` (tiles_bench.cpp): a raster audit traced in tiles against the same
/// audit untiled, time and peak memory (issue 16: tiling overhead ≤ 10 %).
struct TilesBenchOptions {
  double size_m = 1000.0;  ///< procedural city side
  std::size_t triangles = 200'000;
  double samples_millions = 4.0;  ///< target samples over the city
  int cameras = 400;              ///< on a square lattice, 200 m up
  int tile_rows = 0;              ///< 0 = about 16 tiles
  int repeats = 3;
};
/// Runs the tiling benchmark and prints its result to stdout. Throws vantage::Error.
void run_tiles_bench(const TilesBenchOptions& options);

/// `vantage bench --scale` (scale_bench.cpp): a city-scale audit through the CLI on 1 and 2 MPI
/// ranks and 1 and 2 threads (time, peak memory per process), the per-tile overhead, a model of N
/// nodes (issue 16). Writes its city and runs under the temporary directory, removed after.
struct ScaleBenchOptions {
  double size_m = 2000.0;  ///< city side (4 km²)
  std::size_t triangles = 10'000'000;
  double resolution_m = 0.25;  ///< target cell (64 M samples over 4 km²)
  int cameras = 2000;          ///< on a square lattice, 120 m up
  bool mpi = true;             ///< also the 2-rank runs (mpirun)
};
/// Runs the scale benchmark and prints its result to stdout. Throws std::runtime_error when a run fails.
void run_scale_bench(const ScaleBenchOptions& options);

/// `vantage bench --dem [FILE]` (dem_bench.cpp): a DEM resampled to size × size cells, its load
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

/// `vantage bench --optimize MESH` (optimize_bench.cpp): a side × side lattice over the mesh,
/// height_m above the surface; prints optimize time / one audit (target ≤ 20).
struct OptimizeBenchOptions {
  std::string mesh;           ///< e.g. meshes/city_small.obj
  int side = 10;              ///< waypoints per lattice side (100 by default)
  double height_m = 60.0;     ///< input height above the surface
  double resolution_m = 0.0;  ///< target resolution (0 = default)
  double fov_deg = 90.0;
  int repeats = 3;  ///< timed runs of each measurement; medians are reported
  int threads = 0;  ///< 0 = all cores
  std::uint64_t seed = 1;
};
/// Runs the optimizer benchmark and prints its results to stdout. Throws vantage::Error.
void run_optimize_bench(const OptimizeBenchOptions& options);

/// `vantage bench --setcover` (setcover_bench.cpp): the greedy set cover on synthetic visible sets.
struct SetCoverBenchOptions {
  std::size_t candidates = 10'000;
  int raster_side = 1000;  ///< samples = side²
  std::uint64_t seed = 1;
  double target_fraction = 0.99;
};
/// Builds the sets, runs the greedy, prints time, memory and counts to stdout.
void run_setcover_bench(const SetCoverBenchOptions& options);

/// `vantage bench --tour` (tour_bench.cpp): the ETSP order on TSPLIB against the proven optima,
/// then the tour methods on seeded random waypoints; one thread.
struct TourBenchOptions {
  std::string tsplib_dir;         ///< instances + optima.txt; empty = the shared data's tsplib/
  std::size_t max_cities = 1000;  ///< larger instances are left out
  int waypoints = 1000;           ///< random waypoints of the method table
  double side_m = 10'000.0;       ///< in a square of this side
  double turn_radius_m = 50.0;    ///< ρ
  int headings = 16;              ///< of the DP
  double delta_m = 20.0;          ///< neighbourhood radius of the δ-DP
  int boundary_samples = 8;       ///< of the δ-DP
  int repeats = 3;                ///< timed runs; medians are reported
  bool json = false;              ///< one JSON object per row instead of tables
  std::uint64_t seed = 1;
};
/// Runs both tables and prints them to stdout. Throws vantage::Error.
void run_tour_bench(const TourBenchOptions& options);

/// `vantage bench --planners` (planners_bench.cpp): the two fleet partitioners of the library on
/// the same inputs, ratios per input and medians.
struct PlannersBenchOptions {
  int seeds = 5;                               ///< random scenes per kind
  std::string mesh = "meshes/city_small.obj";  ///< the site of the fleet trajectories
  int fleet_waypoints = 40;                    ///< waypoints of each fleet scene
  double turn_radius_m = 40.0;                 ///< ρ of the fleet tours
  int repeats = 3;                             ///< timed runs; medians are reported
  bool json = false;
};
/// Runs the table and prints it to stdout. Throws vantage::Error.
void run_planners_bench(const PlannersBenchOptions& options);

/// `vantage bench --trajectory MESH` (trajectory_bench.cpp): Algorithm 2 (SOM + LIO) on seeded
/// random waypoints over MESH, on one thread, with the time split into its parts.
struct TrajectoryBenchOptions {
  std::string mesh;  ///< the scene (default meshes/city_small.obj)
  int waypoints = 100;
  double min_height_m = 30.0, max_height_m = 80.0;  ///< above the surface under each waypoint
  int repeats = 3;
  std::uint64_t seed = 1;
};
/// Prints the table to stdout. Throws vantage::Error.
void run_trajectory_bench(const TrajectoryBenchOptions& options);

/// `vantage bench --revisit` (revisit_bench.cpp): the revisit kernel over 1M samples and 3
/// aircraft × `positions` over 3 periods, against a plain video audit of the same positions.
struct RevisitBenchOptions {
  double samples_millions = 1.0;
  int positions = 500;  ///< per aircraft loop
  int repeats = 3;      ///< timed runs; medians are reported
};
/// Runs the revisit benchmark and prints its results to stdout. Throws vantage::Error.
void run_revisit_bench(const RevisitBenchOptions& options);

/// `vantage bench --batch` (batch_bench.cpp): `plans` plans of `waypoints` waypoints over a generated
/// city through one `vantage batch` against one `vantage audit` per plan (issue 32: ratio ≤ 0.6).
struct BatchBenchOptions {
  int plans = 20;
  int waypoints = 8;
  std::size_t triangles = 2'000'000;
  double size_m = 1000.0;
  double resolution_m = 2.0;
  int threads = 0;
  int repeats = 1;  ///< timed runs of both, interleaved; medians are reported
};
/// Writes the city and the plans under the temporary directory, times both, prints, removes them. Throws vantage::Error.
void run_batch_bench(const BatchBenchOptions& options);

/// `vantage bench --photos` (photos_bench.cpp): the metadata of `photos` geotagged JPEGs read
/// through the isolated reader and in-process (issue 28: 2000 photos ≤ 2 s on one core).
struct PhotosBenchOptions {
  int photos = 2000;
  int repeats = 3;  ///< timed runs; medians are reported
};
/// Writes the photos under the temporary directory, times the reads, prints, removes them. Throws vantage::Error.
void run_photos_bench(const PhotosBenchOptions& options);
/// `vantage bench --sight [MESH]`: line of sight (with Fresnel) and return to home along a plan at
/// a fine step, against the audit of the same plan (sight_bench.cpp).
struct SightBenchOptions {
  std::string mesh = "meshes/city_small.obj";
  std::string plan = "meshes/city_small.waypoints.csv";
  double step_m = 1.0;
  double rth_altitude_m = 60.0;
  int repeats = 5;
};

void run_sight_bench(const SightBenchOptions& options);
/// `vantage bench --plan-memory` (plan_memory_bench.cpp): peak resident memory per waypoint of
/// a CLI audit (default outputs) of a waypoint CSV and of a KML LineString, from two plan sizes
/// over the same 400 m plane (the slope between them, so the scene and target cancel out).
struct PlanMemoryBenchOptions {
  std::size_t small = 20'000;   ///< waypoints of the smaller plan
  std::size_t large = 200'000;  ///< waypoints of the larger plan
};
/// Runs the plan-memory benchmark and prints its results to stdout. Throws std::runtime_error
/// when an audit fails.
void run_plan_memory_bench(const PlanMemoryBenchOptions& options);

}  // namespace vantage::bench
