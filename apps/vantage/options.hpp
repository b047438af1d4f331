#pragma once
// The option groups every command declares the same way, bound straight to the library's input
// structs, and the few things every command prints.
#include <CLI/CLI.hpp>

#include <atomic>
#include <chrono>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "vantage/core/budget.hpp"
#include "vantage/core/parallel.hpp"
#include "vantage/coverage/mpi_world.hpp"
#include "vantage/coverage/visibility.hpp"
#include "vantage/io/staged_directory.hpp"
#include "vantage/plan/fleet/fleet.hpp"
#include "vantage/plan/planner_status.hpp"
#include "vantage/report/fleet_files.hpp"
#include "vantage/site/plan_source.hpp"
#include "vantage/site/site.hpp"

namespace vantage::cli {

/// --mesh --dem --up --scale --obstacles --level-height --ground-margin --crs --origin
/// --area --area-crs --resolution.
void add_site_options(CLI::App* app, site::SiteInputs& in);
/// --waypoints, --plan (one of them, checked at run time) and --kml-relative.
void add_plan_options(CLI::App* app, site::PlanInputs& in);
/// --camera-fov --max-range --max-gsd --max-incidence --pixel-pitch --focal.
void add_camera_options(CLI::App* app, coverage::VisibilityOptions& vis);

/// The camera model and pose options of `audit`: --camera cone|frustum, --camera-preset,
/// --sensor WxH (mm), --image WxH (px), --orientation, --heading along-track|fixed DEG,
/// --gimbal-pitch, and --target raster|surface with --seed. Read after parsing by apply().
struct CameraChoice {
  std::string model = "cone";
  std::string preset;
  std::string sensor, image;
  std::string orientation;  ///< "landscape", "portrait", or empty: the plan's (QGC CameraCalc), else landscape
  std::vector<std::string> heading;
  std::optional<double> gimbal_pitch_deg;
  std::string target = "raster";
  std::uint64_t seed = 1;
  const CLI::Option* focal = nullptr;  ///< --focal / --pixel-pitch of add_camera_options, to know if they were given
  const CLI::Option* pitch = nullptr;
  /// Sets vis.frustum and the attitude overrides. Throws a usage error naming the option.
  void apply(coverage::VisibilityOptions& vis, camera::AttitudeOverrides& attitude) const;
};
/// Declares CameraChoice's options; call after add_camera_options (it reuses --focal, --pixel-pitch).
void add_frustum_options(CLI::App* app, CameraChoice& choice);

/// --out (required), --threads, -q/--quiet, --max-memory, --no-view3d / --view3d and (unless the
/// command binds its own) --max-seconds.
struct RunOptions {
  std::string out;
  int threads = 0;
  bool quiet = false;
  std::string max_memory;       ///< "500M", "4G"; empty = the default share of physical RAM
  double max_seconds = 0.0;     ///< wall-clock budget of the whole run; 0 = none
  double finish_seconds = 0.0;  ///< extra time for finishing a best-so-far result (core/budget.hpp)
  /// --no-view3d leaves view3d.html out; --view3d asks for it in a batch row, which writes none
  /// by default (a page of megabytes per row, mostly the same three.js: batch.md).
  bool no_view3d = false, view3d = false;
  bool write_view3d(bool batch_row = false) const { return !no_view3d && (view3d || !batch_row); }
  /// Throws a usage error for a negative --threads, a bad --max-memory or --max-seconds, an empty --out.
  void validate() const;
};
/// `time_option` false: the command binds --max-seconds itself (optimize) and copies it into max_seconds.
void add_run_options(CLI::App* app, RunOptions& run, const std::string& out_help, bool time_option = true);
/// ", view3d.html" when the committed output directory `out` holds one (the "wrote" lines), else "".
std::string view3d_listed(const std::string& out);

/// --out-plan FILE (`out_help` says what goes in it) and --plan-format.
void add_out_plan_options(CLI::App* app, std::string& out_plan, std::string& plan_format, const std::string& out_help);

/// One run of a command: its start time, its budgets (core/budget.hpp), its thread limit and its
/// staged output directory, set up in that order after RunOptions::validate. Nothing reaches --out before out.commit().
struct Run {
  explicit Run(const RunOptions& options);
  std::chrono::steady_clock::time_point started;
  /// --max-seconds (and the finishing time of RunOptions): the command passes it to every long
  /// library call (the site, the visibility options, the planners' parameters).
  Budget budget;
  ThreadLimit limit;
  io::StagedDirectory out;
  /// Writes report.html into the staged set (the page `vantage report` writes over the folder:
  /// report/html_report.hpp), then commits the set, so that a run whose page fails writes
  /// nothing either. Cost: reading the result files back and checksumming the inputs once.
  /// Throws what write_html_report and StagedDirectory::commit throw.
  void commit();
};
/// A worker MPI rank's part of a Run: the budgets and the thread limit; no output directory
/// (rank 0 writes every file).
struct WorkerRun {
  explicit WorkerRun(const RunOptions& options);
  Budget budget;
  ThreadLimit limit;
};

/// What a finished command measured, for a batch's summary row (NaN / nullopt where it does not apply).
struct CommandOutcome {
  double coverage = 0.0;  ///< share of the target seen
  double covered_area_m2 = 0.0;
  std::optional<std::size_t> holes, unsafe_legs;
  double gsd_p95_cm = 0.0;  ///< NaN when no sample was seen
};

/// An exit code other than 0 or an error's for a command that finished (vantage batch: 3 when
/// some rows failed); 0 unless set.
void set_exit_code(int code);
int requested_exit_code();

/// The budget of the run this process made last (Run, WorkerRun); unlimited before.
const Budget& run_budget();

/// The MPI world this process runs in (main sets it when started by mpirun or with --mpi), or null.
coverage::MpiWorld* mpi_world();
void set_mpi_world(coverage::MpiWorld* world);

/// The .obj a `vantage mesh` command writes.
struct MeshOutput {
  std::string out;
  bool force = false;
  /// Fails before any work is done, so a refused run costs nothing: the file must end in .obj
  /// and, without --force, must not exist (nothing a user has is overwritten without asking).
  void check() const;
};
/// --out (required) and --force.
void add_mesh_output_options(CLI::App* app, MeshOutput& output);

/// --hillshade auto|on|off into `mode`.
void add_hillshade_option(CLI::App* app, std::string& mode);
/// The hillshade decision: "on", or "auto" on a DEM or prisms.
bool hillshade_on(const std::string& mode, const site::Site& site);

/// Prints what the site loaded (unless quiet) and its warnings (on stderr, when `warnings`).
void print_site(const site::Site& site, bool quiet, bool warnings = true);
/// Prints the target line: samples, raster and how its resolution was chosen.
void print_target(const coverage::Target& target, const site::Site& site, bool quiet);
/// "vantage: warning: …" on stderr.
void warn(const std::string& message);

/// --fleet --horizon --revisit --max-uavs of plan tour and plan trajectory.
struct FleetOptions {
  std::string fleet = "partition";
  std::optional<double> horizon_s, revisit_s;
  std::optional<int> max_uavs;
  plan::fleet::FleetMode mode() const { return plan::fleet::parse_fleet_mode(fleet); }
  /// Any of --horizon, --revisit, --max-uavs given.
  bool any() const { return horizon_s || revisit_s || max_uavs; }
  /// Throws a usage error naming the option (--uavs below 1, --horizon or --revisit not
  /// positive, --max-uavs below 1 or without --revisit, an unknown --fleet).
  void validate(int uavs) const;
};
void add_fleet_options(CLI::App* app, FleetOptions& o);
/// fleet.json's record: per aircraft its input waypoints in flight order (`orders`), loop length
/// and route (period, offset), the evaluation and the --max-uavs curve.
report::FleetRecord fleet_record(const FleetOptions& o, const std::vector<coverage::TimedRoute>& routes,
                                 const std::vector<std::vector<std::size_t>>& orders, const std::vector<double>& lengths_m,
                                 const plan::fleet::FleetEvaluation& e, const std::optional<plan::fleet::FleetSizing>& sizing);
/// The fleet's lines on stdout.
void print_fleet(const report::FleetRecord& r, const std::string& out);
/// The revisit evaluation of `routes` (--horizon, --revisit), the --max-uavs sizing over
/// `routes_for`, and fleet.json / revisit.png / revisit.tif staged into `out`; returns the record.
/// `status` is the planned loops' (fleet.json's status, made worse when the sizing's plans stop
/// at the budget of `visibility`). `revisit_out`: also a copy of the per-sample revisit (the 3D view's).
report::FleetRecord write_fleet_evaluation(io::StagedDirectory& out, const site::Site& site, const coverage::Target& target,
                                           const coverage::VisibilityOptions& visibility, const FleetOptions& o,
                                           const std::vector<coverage::TimedRoute>& routes,
                                           const std::vector<std::vector<std::size_t>>& orders,
                                           const std::vector<double>& lengths_m, const plan::fleet::RoutesFor& routes_for,
                                           plan::PlannerStatus status, coverage::RevisitResult* revisit_out = nullptr);

/// A progress callback that prints "tracing NN %" on stderr when it is a terminal and not quiet;
/// empty otherwise. `shown` must outlive it. Call end_progress after the work.
std::function<void(double)> progress_printer(bool quiet, std::atomic<int>& shown);
void end_progress(const std::function<void(double)>& progress);

}  // namespace vantage::cli
