// vantage bench: speed and memory of the visibility kernel against a bare Embree loop over the
// same rays in the same run (issue 2's benchmark). Medians over --repeats runs.
#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "bench.hpp"
#include "bench_support.hpp"
#include "vantage/core/error.hpp"
#include "vantage/core/parallel.hpp"
#include "vantage/coverage/visibility.hpp"
#include "vantage/geometry/procedural.hpp"
#include "vantage/io/mesh.hpp"

namespace vantage::bench {
namespace {

struct SceneSpec {
  std::string name;
  geometry::TriangleMesh mesh;
  double agl_m;  // camera height above the surface below it
};

nlohmann::ordered_json bench_scene(SceneSpec spec, const KernelBenchOptions& o) {
  const std::size_t triangles = spec.mesh.triangle_count();
  const Aabb3 box = spec.mesh.bounds();
  auto t0 = Clock::now();
  const scene::Scene sc = mesh_scene(std::move(spec.mesh));
  const double build_s = seconds_since(t0);

  const double rss_before = rss_mb();
  const double area = (box.max.x() - box.min.x()) * (box.max.y() - box.min.y());
  const double resolution_m = std::sqrt(area / (o.samples_millions * 1e6));
  t0 = Clock::now();
  const auto target = raster_target(sc, resolution_m);
  const double target_s = seconds_since(t0);

  // A lattice of cameras at a fixed height above the surface below each (a survey at AGL).
  std::vector<Vec3> cams;
  for (const Vec2& q : lattice_xy(box, o.cameras_per_side)) {
    const auto top = sc.top_surface(q.x(), q.y());
    cams.emplace_back(q.x(), q.y(), (top ? top->position.z() : box.max.z()) + spec.agl_m);
  }

  coverage::VisibilityKernel kernel(sc, target, coverage::VisibilityOptions{});
  coverage::CoverageResult result = kernel.accumulate(cams);  // warm-up, and the result checked below
  const double rss_after = rss_mb();
  const double peak_mb = peak_rss_mb();

  // Kernel and bare loop alternate, run by run, so that both see the same machine (a shared
  // VM's speed drifts by tens of percent within seconds); the medians are compared.
  auto rec = kernel.record_rays(cams);
  std::uint64_t occluded = kernel.trace_recorded(rec);
  // CPU seconds beside the wall seconds: on a machine shared with other work the wall ratio
  // swings by ±0.05 from run to run of one binary, the CPU-time ratio far less.
  std::vector<double> kernel_t, bare_t, kernel_cpu, bare_cpu;
  for (int r = 0; r < o.repeats; ++r) {
    double c0 = cpu_seconds();
    kernel_t.push_back(seconds_of([&] { result = kernel.accumulate(cams); }));
    kernel_cpu.push_back(cpu_seconds() - c0);
    c0 = cpu_seconds();
    bare_t.push_back(seconds_of([&] { occluded = kernel.trace_recorded(rec); }));
    bare_cpu.push_back(cpu_seconds() - c0);
  }
  const double kernel_s = median(kernel_t), bare_s = median(bare_t);

  double k1_s = 0;
  if (o.scaling) {
    ThreadLimit one(1);
    k1_s = median_seconds(o.repeats, [&] { kernel.accumulate(cams); });
  }
  std::uint64_t seen = 0;
  for (auto s : result.camera_seen) seen += s;

  const double samples_x_cameras = static_cast<double>(target.size()) * static_cast<double>(cams.size());
  nlohmann::ordered_json j;
  j["scene"] = spec.name;
  j["triangles"] = triangles;
  j["samples"] = target.size();
  j["resolution_m"] = target.resolution_m;
  j["cameras"] = cams.size();
  j["camera_agl_m"] = spec.agl_m;
  j["rays_cast"] = result.rays_cast;
  j["footprint_pairs"] = result.footprint_pairs;
  j["samples_x_cameras"] = samples_x_cameras;
  j["rays_per_pair"] = static_cast<double>(result.rays_cast) / samples_x_cameras;
  j["kernel_rays_per_s"] = static_cast<double>(result.rays_cast) / kernel_s;
  j["bare_rays_per_s"] = static_cast<double>(rec.rays) / bare_s;
  j["ratio"] = (static_cast<double>(result.rays_cast) / kernel_s) / (static_cast<double>(rec.rays) / bare_s);
  j["cpu_ratio"] =
      (static_cast<double>(result.rays_cast) / median(kernel_cpu)) / (static_cast<double>(rec.rays) / median(bare_cpu));
  j["same_rays"] = rec.rays == result.rays_cast && occluded == result.rays_cast - seen;
  j["kernel_s_median"] = kernel_s;
  j["bare_s_median"] = bare_s;
  j["threads"] = max_threads();
  if (o.scaling) j["speedup_vs_1_thread"] = k1_s / kernel_s;
  j["coverage"] = [&] {
    std::size_t c = 0;
    for (auto v : result.count) c += v > 0;
    return static_cast<double>(c) / static_cast<double>(target.size());
  }();
  j["build_s"] = build_s;
  j["target_s"] = target_s;
  j["peak_rss_mb"] = peak_mb;
  j["rss_mb_per_million_samples"] = (rss_after - rss_before) / (static_cast<double>(target.size()) / 1e6);
  j["repeats"] = o.repeats;
  return j;
}

void print_human(const nlohmann::ordered_json& j) {
  std::printf("%-10s %9zu tris  %8zu samples  %4zu cams  %10.0f rays (%.4f of samples x cameras)\n",
              j["scene"].get<std::string>().c_str(), j["triangles"].get<std::size_t>(), j["samples"].get<std::size_t>(),
              j["cameras"].get<std::size_t>(), j["rays_cast"].get<double>(), j["rays_per_pair"].get<double>());
  std::printf("           kernel %.2f M rays/s   bare rtcOccluded16 %.2f M rays/s   ratio %.3f (CPU time %.3f)%s\n",
              j["kernel_rays_per_s"].get<double>() / 1e6, j["bare_rays_per_s"].get<double>() / 1e6, j["ratio"].get<double>(),
              j["cpu_ratio"].get<double>(), j["same_rays"].get<bool>() ? "" : "  (ray sets differ!)");
  std::printf("           %d threads%s, build %.2f s, target %.2f s, peak RSS %.0f MB, %.1f MB per million samples\n",
              j["threads"].get<int>(),
              j.contains("speedup_vs_1_thread")
                  ? (", " + std::to_string(j["speedup_vs_1_thread"].get<double>()).substr(0, 4) + "x vs 1 thread").c_str()
                  : "",
              j["build_s"].get<double>(), j["target_s"].get<double>(), j["peak_rss_mb"].get<double>(),
              j["rss_mb_per_million_samples"].get<double>());
  std::fflush(stdout);
}

}  // namespace

void run_kernel_bench(const KernelBenchOptions& o) {
  if (o.repeats < 1) throw_usage_error("--repeats must be at least 1");
  if (o.cameras_per_side < 1) throw_usage_error("--cameras-per-side must be at least 1");
  if (!(o.samples_millions > 0)) throw_usage_error("--samples must be positive");
  auto run = [&](SceneSpec spec) {
    const auto j = bench_scene(std::move(spec), o);
    if (o.json) print_json_line(j);
    else print_human(j);
  };
  for (const auto& s : o.scenes)
    if (s != "mountains" && s != "city" && s != "none") throw_usage_error("--scene must be mountains, city or none, got " + s);
  // One scene at a time, generated just before it runs, so that peak memory is per scene.
  for (const auto& s : o.scenes) {
    reset_peak_rss();
    if (s == "mountains") {
      geometry::MountainParams p;
      p.triangles = o.mountain_triangles;
      run({"mountains", geometry::make_mountains(p), 120.0});
    } else if (s == "city") {
      geometry::CityParams p;
      p.triangles = o.city_triangles;
      run({"city", geometry::make_city(p), 60.0});
    }
  }
  for (const auto& m : o.meshes) {
    reset_peak_rss();
    run({m, io::load_mesh(m).mesh, 60.0});
  }
}

}  // namespace vantage::bench
