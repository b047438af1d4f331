// vantage bench: speed and memory of the visibility kernel against a bare Embree loop over the
// same rays in the same run (issue 2's benchmark). Medians over --repeats runs.
#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

#include "commands.hpp"
#include "process_memory.hpp"
#include "vantage/core/error.hpp"
#include "vantage/core/parallel.hpp"
#include "vantage/coverage/sampling.hpp"
#include "vantage/coverage/visibility.hpp"
#include "vantage/geometry/procedural.hpp"
#include "vantage/io/mesh.hpp"

namespace vantage::cli {
namespace {

struct BenchOptions {
  std::vector<std::string> scenes = {"mountains", "city"};
  std::vector<std::string> meshes;
  std::size_t mountain_triangles = 2'000'000;
  std::size_t city_triangles = 120'000;
  int cameras_per_side = 10;
  double samples_millions = 1.0;
  int repeats = 11;
  bool json = false;
  bool scaling = true;
};

double seconds_since(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}


template <class F>
double median_seconds(int repeats, F&& f) {
  std::vector<double> t;
  for (int r = 0; r < repeats; ++r) {
    const auto t0 = std::chrono::steady_clock::now();
    f();
    t.push_back(seconds_since(t0));
  }
  std::sort(t.begin(), t.end());
  return t[t.size() / 2];
}

double median_of(std::vector<double> t) {
  std::sort(t.begin(), t.end());
  const std::size_t n = t.size();
  return n % 2 ? t[n / 2] : 0.5 * (t[n / 2 - 1] + t[n / 2]);
}

struct SceneSpec {
  std::string name;
  geometry::TriangleMesh mesh;
  double agl_m;  // camera height above the surface below it
};

nlohmann::ordered_json bench_scene(SceneSpec spec, const BenchOptions& o) {
  const std::size_t triangles = spec.mesh.triangle_count();
  const Aabb3 box = spec.mesh.bounds();
  auto t0 = std::chrono::steady_clock::now();
  scene::Scene sc;
  sc.add_mesh(std::move(spec.mesh));
  sc.commit();
  const double build_s = seconds_since(t0);

  const double rss_before = proc_status_mb("VmRSS:");
  coverage::SamplingOptions so;
  const double area = (box.max.x() - box.min.x()) * (box.max.y() - box.min.y());
  so.resolution_m = std::sqrt(area / (o.samples_millions * 1e6));
  t0 = std::chrono::steady_clock::now();
  const auto target = coverage::build_raster_target(sc, so);
  const double target_s = seconds_since(t0);

  // A lattice of cameras at a fixed height above the surface below each (a survey at AGL).
  std::vector<Vec3> cams;
  const int n = o.cameras_per_side;
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const double x = box.min.x() + (i + 0.5) * (box.max.x() - box.min.x()) / n;
      const double y = box.min.y() + (j + 0.5) * (box.max.y() - box.min.y()) / n;
      const auto top = sc.top_surface(x, y);
      cams.emplace_back(x, y, (top ? top->position.z() : box.max.z()) + spec.agl_m);
    }

  coverage::VisibilityKernel kernel(sc, target, coverage::VisibilityOptions{});
  coverage::CoverageResult result = kernel.accumulate(cams);  // warm-up, and the result checked below
  const double rss_after = proc_status_mb("VmRSS:");
  const double peak_mb = proc_status_mb("VmHWM:");

  // Kernel and bare loop alternate, run by run, so that both see the same machine (a shared
  // VM's speed drifts by tens of percent within seconds); the medians are compared.
  auto rec = kernel.record_rays(cams);
  std::uint64_t occluded = kernel.trace_recorded(rec);
  std::vector<double> kernel_t, bare_t;
  for (int r = 0; r < o.repeats; ++r) {
    kernel_t.push_back(median_seconds(1, [&] { result = kernel.accumulate(cams); }));
    bare_t.push_back(median_seconds(1, [&] { occluded = kernel.trace_recorded(rec); }));
  }
  const double kernel_s = median_of(kernel_t), bare_s = median_of(bare_t);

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
  std::printf("           kernel %.2f M rays/s   bare rtcOccluded16 %.2f M rays/s   ratio %.3f%s\n",
              j["kernel_rays_per_s"].get<double>() / 1e6, j["bare_rays_per_s"].get<double>() / 1e6, j["ratio"].get<double>(),
              j["same_rays"].get<bool>() ? "" : "  (ray sets differ!)");
  std::printf("           %d threads%s, build %.2f s, target %.2f s, peak RSS %.0f MB, %.1f MB per million samples\n",
              j["threads"].get<int>(),
              j.contains("speedup_vs_1_thread")
                  ? (", " + std::to_string(j["speedup_vs_1_thread"].get<double>()).substr(0, 4) + "x vs 1 thread").c_str()
                  : "",
              j["build_s"].get<double>(), j["target_s"].get<double>(), j["peak_rss_mb"].get<double>(),
              j["rss_mb_per_million_samples"].get<double>());
}

void run_bench(const BenchOptions& o) {
  if (o.repeats < 1) throw_usage_error("--repeats must be at least 1");
  if (o.cameras_per_side < 1) throw_usage_error("--cameras-per-side must be at least 1");
  if (!(o.samples_millions > 0)) throw_usage_error("--samples must be positive");
  auto run = [&](SceneSpec spec) {
    const auto j = bench_scene(std::move(spec), o);
    if (o.json)
      std::printf("%s\n", j.dump().c_str());
    else
      print_human(j);
    std::fflush(stdout);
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

}  // namespace

void setup_bench(CLI::App& app) {
  auto opt = std::make_shared<BenchOptions>();
  auto* sub = app.add_subcommand("bench", "Benchmark the visibility kernel against a bare Embree loop over the same rays");
  sub->add_option("--scene", opt->scenes, "Procedural scenes to run: mountains, city (default both), none");
  sub->add_option("--mesh", opt->meshes, "Also benchmark these mesh files (cameras 60 m above the surface)");
  sub->add_option("--mountain-triangles", opt->mountain_triangles, "Triangles of the mountain mesh (default 2000000)");
  sub->add_option("--city-triangles", opt->city_triangles, "Triangles of the city mesh (default 120000)");
  sub->add_option("--cameras-per-side", opt->cameras_per_side, "Camera lattice n x n (default 10)");
  sub->add_option("--samples", opt->samples_millions, "Target samples, millions (default 1)");
  sub->add_option("--repeats", opt->repeats, "Timed runs per measurement; the median is reported (default 11)");
  sub->add_flag("--json", opt->json, "One JSON object per scene on stdout");
  sub->add_flag("!--no-scaling", opt->scaling, "Skip the 1-thread run");
  // --dem [FILE]: the DEM benchmark (bench_dem.cpp) instead of the scenes.
  auto dem = std::make_shared<DemBenchOptions>();
  auto* dem_flag = sub->add_option("--dem", dem->dem,
                                   "Run the DEM benchmark instead: resample FILE (default: the shared Rainier UTM crop), "
                                   "audit cameras against GDAL's viewshed")
                       ->expected(0, 1);
  sub->add_option("--dem-size", dem->size, "DEM benchmark: cells per side after resampling (default 4000)");
  sub->add_option("--dem-cameras", dem->cameras, "DEM benchmark: cameras (default 200)");
  // --optimize MESH: optimizer time over one audit (bench_optimize.cpp).
  auto optb = std::make_shared<OptimizeBenchOptions>();
  auto* opt_flag = sub->add_option("--optimize", optb->mesh,
                                   "Run the optimizer benchmark instead: a lattice plan over MESH, optimize time / one audit");
  sub->add_option("--optimize-side", optb->side, "Optimizer benchmark: waypoints per lattice side (default 10 = 100)");
  sub->add_option("--optimize-height", optb->height_m, "Optimizer benchmark: input height above the surface, m (default 60)");
  // --setcover: lazy greedy over synthetic visible sets (bench_setcover.cpp).
  auto sc = std::make_shared<SetCoverBenchOptions>();
  auto sc_on = std::make_shared<bool>(false);
  auto* sc_flag = sub->add_flag("--setcover", *sc_on, "Run the greedy set cover benchmark instead (10k candidates x 1M samples)");
  sub->add_option("--setcover-candidates", sc->candidates, "Set cover benchmark: candidates (default 10000)");
  sub->callback([opt, dem, dem_flag, optb, opt_flag, sc, sc_on, sc_flag]() {
    const int modes = (dem_flag->count() > 0) + (opt_flag->count() > 0) + (sc_flag->count() > 0);
    if (modes > 1) throw_usage_error("bench: choose one of --dem, --optimize, --setcover");
    if (sc_flag->count() > 0) {
      run_setcover_bench(*sc);
      return;
    }
    if (opt_flag->count() > 0) {
      optb->repeats = opt->repeats;
      run_optimize_bench(*optb);
      return;
    }
    if (dem_flag->count() == 0) return run_bench(*opt);
    dem->repeats = opt->repeats;
    dem->json = opt->json;
    run_dem_bench(*dem);
  });
}

}  // namespace vantage::cli
