// vantage bench --batch: many small plans on one large scene through `vantage batch` (the scene
// loaded once) against one `vantage audit` process per plan (issue 32: batch ≤ 0.6× the separate
// runs on 20 plans of 8 waypoints over a 2 M-triangle city at 2 m). Both run as child processes of
// this program, interleaved, so that each pays the same start-up.
#include <fmt/core.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <system_error>
#include <vector>

#include "bench.hpp"
#include "bench_support.hpp"
#include "vantage/core/error.hpp"
#include "vantage/core/rng.hpp"
#include "vantage/geometry/procedural.hpp"
#include "vantage/io/obj_writer.hpp"

namespace vantage::bench {
namespace fs = std::filesystem;

namespace {

// `plans` plans of `waypoints` waypoints each: short lines over the city at 60-90 m, seeded.
void write_plans(const fs::path& dir, const BatchBenchOptions& o, double size_m) {
  Rng rng(7);
  std::ofstream manifest(dir / "plans.csv");
  manifest << "id,waypoints\n";
  for (int p = 0; p < o.plans; ++p) {
    const std::string name = fmt::format("p{:02d}.csv", p);
    std::ofstream plan(dir / name);
    plan << "x,y,z\n";
    const double x0 = rng.uniform(0.15, 0.85) * size_m, y0 = rng.uniform(0.15, 0.85) * size_m, z = rng.uniform(60.0, 90.0);
    for (int k = 0; k < o.waypoints; ++k) plan << fmt::format("{:.2f},{:.2f},{:.1f}\n", x0 + 25.0 * k - 87.5, y0, z);
    manifest << fmt::format("p{:02d},{}\n", p, name);
  }
}

}  // namespace

void run_batch_bench(const BatchBenchOptions& o) {
  if (o.plans < 1 || o.waypoints < 1 || o.triangles < 1000) throw_usage_error("--batch-plans, --batch-waypoints must be >= 1");
  const fs::path dir = fs::temp_directory_path() / fmt::format("vantage_bench_batch_{}", ::getpid());
  std::error_code ec;
  fs::remove_all(dir, ec);
  fs::create_directories(dir);
  geometry::CityParams city;
  city.size_x_m = city.size_y_m = o.size_m;
  city.triangles = o.triangles;
  const auto mesh = geometry::make_city(city);
  io::write_obj((dir / "city.obj").string(), mesh);
  write_plans(dir, o, o.size_m);
  const std::string exe = self_path(), d = dir.string();
  const std::string site = fmt::format("--mesh {}/city.obj --resolution {} --threads {}", d, o.resolution_m, o.threads);
  fmt::print("batch benchmark: {} plans of {} waypoints over a {:.0f} m city of {} triangles at {} m, {} thread(s), {} repeats\n",
             o.plans, o.waypoints, o.size_m, mesh.triangles.size(), o.resolution_m, o.threads, o.repeats);
  std::vector<double> batch_s, separate_s;
  for (int r = 0; r < o.repeats; ++r) {
    const ChildRun b = run_command(fmt::format("{} batch {}/plans.csv {} -q --out {}/batch >/dev/null", exe, d, site, d));
    if (!b.ok) throw Error(ErrorCategory::kInternal, "bench --batch: vantage batch failed");
    batch_s.push_back(b.seconds);
    double total = 0.0;
    for (int p = 0; p < o.plans; ++p) {
      const ChildRun a = run_command(
          fmt::format("{} audit {} --waypoints {}/p{:02d}.csv -q --out {}/alone/p{:02d} >/dev/null", exe, site, d, p, d, p));
      if (!a.ok) throw Error(ErrorCategory::kInternal, "bench --batch: vantage audit failed");
      total += a.seconds;
    }
    separate_s.push_back(total);
    fmt::print("  run {}: batch {:.2f} s, {} separate audits {:.2f} s, ratio {:.3f}\n", r + 1, b.seconds, o.plans, total,
               b.seconds / total);
    std::fflush(stdout);
  }
  const double mb = median(batch_s), ms = median(separate_s);
  fmt::print("batch / separate audits: median {:.3f} ({:.2f} s against {:.2f} s; {:.3f} s per plan in the batch)\n", mb / ms, mb,
             ms, mb / o.plans);
  fs::remove_all(dir, ec);
}

}  // namespace vantage::bench
