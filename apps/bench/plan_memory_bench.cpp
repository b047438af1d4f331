// vantage bench --plan-memory: what a waypoint costs in an audit as a user runs it — the CLI on a
// waypoint CSV and on a KML LineString of N points over a flat 400 m plane, default outputs —
// as the slope of the peak resident memory between two plan sizes (the scene, the target and the
// program itself are the same in both runs and cancel out). Issue 33: ≤ 1 KB per waypoint.
#include <fmt/core.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>

#include "bench.hpp"
#include "bench_support.hpp"
#include "vantage/geometry/extrude.hpp"
#include "vantage/io/georeference.hpp"
#include "vantage/io/obj_writer.hpp"

namespace vantage::bench {
namespace {

constexpr double kSide_m = 400.0;
// Issue 33: at most 1 KB per waypoint in an audit with the default outputs.
constexpr double kTargetBytesPerWaypoint = 1024.0;
// The KML's points in lon/lat from this corner; the plane's local frame is UTM 32N metres about
// the corner's projection (--crs, --origin).
constexpr double kLat0 = 46.4995, kLon0 = 9.0;

// n waypoints 60 m above the plane on a serpentine of 1 m steps (a deterministic spread: every
// point differs, so nothing is shared between waypoints).
Vec2 point(std::size_t k, std::size_t n) {
  const double row = std::floor(static_cast<double>(k) / 380.0), col = static_cast<double>(k % 380);
  const double rows = std::ceil(static_cast<double>(n) / 380.0);
  const double y = 10.0 + (kSide_m - 20.0) * (rows > 1 ? row / (rows - 1) : 0.5);
  return {10.0 + (static_cast<std::size_t>(row) % 2 ? 379.0 - col : col), y};
}

void write_csv(const std::string& path, std::size_t n) {
  std::ofstream out(path);
  out << "x,y,z\n";
  for (std::size_t k = 0; k < n; ++k) {
    const Vec2 p = point(k, n);
    out << fmt::format("{:.3f},{:.3f},60\n", p.x(), p.y());
  }
}

// UTM 32N near its central meridian (9° E), 46.5° N: a metre is 1/111 200° of latitude and
// 1/76 600° of longitude to better than 0.5 % over 400 m, which is all a memory benchmark needs.
void write_kml(const std::string& path, std::size_t n) {
  std::ofstream out(path);
  out << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<kml xmlns=\"http://www.opengis.net/kml/2.2\"><Document><Placemark>"
         "<LineString><altitudeMode>absolute</altitudeMode><coordinates>\n";
  constexpr double kMPerDegLat = 111200.0, kMPerDegLon = 76600.0;
  for (std::size_t k = 0; k < n; ++k) {
    const Vec2 p = point(k, n);
    out << fmt::format("{:.8f},{:.8f},60\n", kLon0 + p.x() / kMPerDegLon, kLat0 + p.y() / kMPerDegLat);
  }
  out << "</coordinates></LineString></Placemark></Document></kml>\n";
}

}  // namespace

void run_plan_memory_bench(const PlanMemoryBenchOptions& o) {
  if (!(o.large > o.small)) throw std::runtime_error("bench --plan-memory: --plan-memory-large must exceed --plan-memory-small");
  const std::string dir = (std::filesystem::temp_directory_path() / fmt::format("vantage-planmem-{}", ::getpid())).string();
  std::filesystem::create_directories(dir);
  const std::string mesh = dir + "/plane.obj";
  io::write_obj(mesh, geometry::ground_rectangle({0.0, 0.0}, {kSide_m, kSide_m}), "vantage bench --plan-memory plane");
  // A 10 m raster (1 600 samples): each camera sees ~100 samples, so the run measures what
  // the plan and its cameras cost, not the visibility of a fine target.
  const std::string audit = fmt::format("{} audit --mesh {} --resolution 10", self_path(), mesh);
  const Vec3 corner = io::Georeference("EPSG:32632").local_from_wgs84(kLat0, kLon0, 0.0);
  const std::string geo = fmt::format(" --crs EPSG:32632 --origin {:.3f},{:.3f},0", corner.x(), corner.y());
  fmt::print(
      "plan memory: audits of N waypoints over a {:.0f} m plane at --resolution 10, default outputs; "
      "peak RSS of the CLI\n",
      kSide_m);
  for (const char* format : {"csv", "kml"}) {
    double peak[2] = {0, 0}, secs[2] = {0, 0};
    const std::size_t sizes[2] = {o.small, o.large};
    for (int s = 0; s < 2; ++s) {
      const std::string plan = fmt::format("{}/plan{}.{}", dir, sizes[s], format);
      const bool kml = std::string(format) == "kml";
      kml ? write_kml(plan, sizes[s]) : write_csv(plan, sizes[s]);
      const std::string out = fmt::format("{}/out_{}_{}", dir, format, sizes[s]);
      const std::string cmd =
          audit + (kml ? geo + " --plan " : " --waypoints ") + plan + " --out " + out + " >" + out + ".log 2>&1";
      const ChildRun r = run_command(cmd);
      if (!r.ok) throw std::runtime_error("bench --plan-memory: this run failed (see " + out + ".log): " + cmd);
      peak[s] = r.peak_mb, secs[s] = r.seconds;
      std::filesystem::remove_all(out);
      std::filesystem::remove(plan);
    }
    const double per_wp_bytes = (peak[1] - peak[0]) * 1024.0 * 1024.0 / static_cast<double>(o.large - o.small);
    fmt::print(
        "  {}: {} waypoints {:6.0f} MB ({:.1f} s), {} waypoints {:6.0f} MB ({:.1f} s) -> {:.0f} bytes per waypoint, "
        "{} the {} byte target\n",
        format, o.small, peak[0], secs[0], o.large, peak[1], secs[1], per_wp_bytes,
        per_wp_bytes <= kTargetBytesPerWaypoint ? "within" : "OVER", kTargetBytesPerWaypoint);
  }
  std::filesystem::remove_all(dir);
}

}  // namespace vantage::bench
