#pragma once
// What the benchmarks share: wall-clock timing and medians of repeats, this process's memory
// (Linux /proc), the scene and camera lattice they measure on, and one JSON line per result.
#include <nlohmann/json.hpp>

#include <chrono>
#include <string>
#include <vector>

#include "vantage/core/clock.hpp"
#include "vantage/core/process_memory.hpp"
#include "vantage/core/types.hpp"
#include "vantage/coverage/target.hpp"
#include "vantage/geometry/triangle_mesh.hpp"
#include "vantage/scene/scene.hpp"

namespace vantage::bench {

using Clock = std::chrono::steady_clock;

using vantage::seconds_since;  // wall seconds since a Clock::time_point (core/clock.hpp)

/// Wall seconds of one call of `f`.
template <class F>
double seconds_of(F&& f) {
  const auto t0 = Clock::now();
  f();
  return seconds_since(t0);
}

/// CPU seconds this process has used so far, all threads (CLOCK_PROCESS_CPUTIME_ID).
double cpu_seconds();

/// The median of `values` (the mean of the middle two for an even count); `values` not empty.
double median(std::vector<double> values);

/// The median wall seconds of `repeats` (≥ 1) calls of `f`.
template <class F>
double median_seconds(int repeats, F&& f) {
  std::vector<double> t;
  for (int r = 0; r < repeats; ++r) t.push_back(seconds_of(f));
  return median(std::move(t));
}

/// Resident memory of this process now, MB (core/process_memory.hpp).
inline double rss_mb() { return static_cast<double>(resident_memory_bytes()) / 1048576.0; }
/// Peak resident memory since the start or the last reset_peak_rss(), MB.
inline double peak_rss_mb() { return static_cast<double>(peak_resident_memory_bytes()) / 1048576.0; }
/// Gives freed memory back and restarts the VmHWM peak (writing 5 to clear_refs), so that the
/// next peak is that of what runs after it.
void reset_peak_rss();

/// One run of a shell command as a child process: its wall time, the largest resident size among
/// it and its descendants (wait4's ru_maxrss, MB) and whether it exited 0.
struct ChildRun {
  double seconds = 0, peak_mb = 0;
  bool ok = false;
};
ChildRun run_command(const std::string& cmd);
/// This program's own path (/proc/self/exe), to run the CLI as a child.
std::string self_path();

/// A committed scene of one mesh.
scene::Scene mesh_scene(geometry::TriangleMesh mesh);

/// The raster target over the whole scene at `resolution_m` (0 = the library's default).
coverage::Target raster_target(const scene::Scene& scene, double resolution_m);

/// Centres of the side × side cells of `box`'s XY extent, row by row from its south-west corner:
/// where the benchmarks put their lattice of cameras.
std::vector<Vec2> lattice_xy(const Aabb3& box, int side);

/// Prints `result` as one JSON line on stdout and flushes it (a long run shows each as it ends).
void print_json_line(const nlohmann::ordered_json& result);

}  // namespace vantage::bench
