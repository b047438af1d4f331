// vantage bench --frustum [MESH]: the kernel with oblique frustum cameras on a 3D surface target
// (every triangle sampled, walls included) against a bare Embree loop over the same rays, the
// ratio metric of the default kernel bench (issue 14).
#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "bench.hpp"
#include "bench_support.hpp"
#include "vantage/core/error.hpp"
#include "vantage/core/parallel.hpp"
#include "vantage/coverage/surface_target.hpp"
#include "vantage/coverage/visibility.hpp"
#include "vantage/io/mesh.hpp"

namespace vantage::bench {

namespace {

// A lattice of about `count` cameras at `agl_m` over the top surface; each looks `pitch_deg`
// down, the four headings in turn (a typical oblique block: every facade direction seen).
std::vector<camera::Pose> oblique_block(const scene::Scene& sc, int count, double agl_m, double pitch_deg) {
  const Aabb3 box = sc.bounds();
  const int side = static_cast<int>(std::lround(std::sqrt(static_cast<double>(count))));
  std::vector<camera::Pose> cams;
  int k = 0;
  for (const Vec2& q : lattice_xy(box, side)) {
    const auto top = sc.top_surface(q.x(), q.y());
    cams.push_back({{q.x(), q.y(), (top ? top->position.z() : box.max.z()) + agl_m}, {90.0 * (k++ % 4), pitch_deg, 0.0}});
  }
  return cams;
}

void print_frustum_bench(const nlohmann::ordered_json& j, const std::string& path, double pitch_deg) {
  std::printf("%s: %zu tris, %zu surface samples at %.2f m, %zu oblique frustum cameras (pitch %.0f)\n", path.c_str(),
              j["triangles"].get<std::size_t>(), j["surface_samples"].get<std::size_t>(), j["resolution_m"].get<double>(),
              j["cameras"].get<std::size_t>(), pitch_deg);
  std::printf("  %.0f rays; kernel %.2f M rays/s, bare rtcOccluded16 %.2f M rays/s, ratio %.3f (median of runs %.3f)%s\n",
              j["rays_cast"].get<double>(), j["kernel_rays_per_s"].get<double>() / 1e6, j["bare_rays_per_s"].get<double>() / 1e6,
              j["ratio"].get<double>(), j["ratio_median_of_runs"].get<double>(),
              j["same_rays"].get<bool>() ? "" : "  (ray sets differ!)");
  std::printf("  %d threads, target built in %.2f s, %d runs\n", j["threads"].get<int>(), j["target_s"].get<double>(),
              j["repeats"].get<int>());
}

}  // namespace

void run_frustum_bench(const FrustumBenchOptions& o) {
  if (o.repeats < 1) throw_usage_error("--repeats must be at least 1");
  if (o.cameras < 4) throw_usage_error("--frustum-cameras must be at least 4");
  if (!(o.resolution_m > 0)) throw_usage_error("--frustum-resolution must be positive");
  const std::string path = o.mesh.empty() ? std::string("meshes/city_small.obj") : o.mesh;
  geometry::TriangleMesh mesh = io::load_mesh(path).mesh;
  const geometry::TriangleMesh copy = mesh;
  const scene::Scene sc = mesh_scene(std::move(mesh));
  auto t0 = Clock::now();
  coverage::SurfaceSamplingOptions so;
  so.resolution_m = o.resolution_m;
  const coverage::Target target = coverage::build_surface_target(sc, copy, so);
  const double target_s = seconds_since(t0);
  const std::vector<camera::Pose> cams = oblique_block(sc, o.cameras, o.agl_m, o.pitch_deg);
  coverage::VisibilityOptions vo;
  vo.frustum = camera::FrustumCamera{};
  const coverage::VisibilityKernel kernel(sc, target, vo);
  coverage::CoverageResult result = kernel.accumulate(cams);
  auto rec = kernel.record_rays(cams);
  std::uint64_t occluded = kernel.trace_recorded(rec);
  std::vector<double> kernel_t, bare_t, ratios;
  for (int r = 0; r < o.repeats; ++r) {
    kernel_t.push_back(seconds_of([&] { result = kernel.accumulate(cams); }));
    bare_t.push_back(seconds_of([&] { occluded = kernel.trace_recorded(rec); }));
    ratios.push_back(bare_t.back() / kernel_t.back());
  }
  std::uint64_t seen = 0;
  for (auto s : result.camera_seen) seen += s;
  const double kernel_s = median(kernel_t), bare_s = median(bare_t);
  nlohmann::ordered_json j;
  j["scene"] = path;
  j["triangles"] = copy.triangle_count();
  j["surface_samples"] = target.size();
  j["resolution_m"] = o.resolution_m;
  j["cameras"] = cams.size();
  j["pitch_deg"] = o.pitch_deg;
  j["rays_cast"] = result.rays_cast;
  j["footprint_pairs"] = result.footprint_pairs;
  j["kernel_rays_per_s"] = static_cast<double>(result.rays_cast) / kernel_s;
  j["bare_rays_per_s"] = static_cast<double>(rec.rays) / bare_s;
  j["ratio"] = (static_cast<double>(result.rays_cast) / kernel_s) / (static_cast<double>(rec.rays) / bare_s);
  j["ratio_median_of_runs"] = median(ratios);
  j["same_rays"] = rec.rays == result.rays_cast && occluded == result.rays_cast - seen;
  j["kernel_s_median"] = kernel_s;
  j["bare_s_median"] = bare_s;
  j["target_s"] = target_s;
  j["threads"] = max_threads();
  j["repeats"] = o.repeats;
  if (o.json) print_json_line(j);
  else print_frustum_bench(j, path, o.pitch_deg);
}

}  // namespace vantage::bench
