// vantage bench --recon [MESH]: the audit of a nadir photogrammetry survey (80 % front, 70 % side
// overlap) with and without the reconstructability pass, in the same run (issue 27: the extra
// cost at most 1× the plain audit).
#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <bit>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

#include "bench.hpp"
#include "bench_support.hpp"
#include "vantage/core/error.hpp"
#include "vantage/core/parallel.hpp"
#include "vantage/coverage/metrics.hpp"
#include "vantage/coverage/reconstruction.hpp"
#include "vantage/coverage/visibility.hpp"
#include "vantage/io/mesh.hpp"

namespace vantage::bench {

namespace {

// A lawnmower survey over the scene's XY bounds at `agl_m` above its lowest point, nadir, heading
// north: photos every (1 − front)·footprint height along the lines, lines (1 − side)·footprint
// width apart (the footprint on the ground, as survey planners compute it).
std::vector<camera::Pose> survey(const Aabb3& box, const camera::FrustumCamera& cam, double agl_m, double front, double side) {
  const double along = (1.0 - front) * agl_m * cam.sensor_height_mm / cam.focal_mm;  // the image's height runs north
  const double across = (1.0 - side) * agl_m * cam.sensor_width_mm / cam.focal_mm;
  std::vector<camera::Pose> poses;
  for (double x = box.min.x() + 0.5 * across; x < box.max.x(); x += across)
    for (double y = box.min.y() + 0.5 * along; y < box.max.y(); y += along)
      poses.push_back({{x, y, box.min.z() + agl_m}, {0.0, -90.0, 0.0}});
  return poses;
}

// FNV-1a over the per-sample values' bits: equal hashes before and after a change of the
// scoring code show the results did not move (docs/benchmarks.md).
std::uint64_t samples_hash(const coverage::SampleReconstruction& r) {
  std::uint64_t h = 1469598103934665603ull;
  const auto mix = [&h](std::uint32_t bits) {
    for (int b = 0; b < 4; ++b) h = (h ^ ((bits >> (8 * b)) & 0xffu)) * 1099511628211ull;
  };
  for (std::size_t s = 0; s < r.recon.size(); ++s) {
    mix(std::bit_cast<std::uint32_t>(r.recon[s]));
    mix(std::bit_cast<std::uint32_t>(r.parallax_deg[s]));
    mix(std::bit_cast<std::uint32_t>(r.tri_error_cm[s]));
    mix(r.views[s]);
  }
  return h;
}

// The timings of the runs, each repeat's audit and reconstructability back to back.
struct ReconTimes {
  std::vector<double> audit, recon, ratios, sets;
};

nlohmann::ordered_json recon_json(const std::string& path, const coverage::Target& target, std::size_t cams,
                                  const ReconBenchOptions& o, const coverage::ReconstructionOptions& ro, const ReconTimes& t,
                                  const coverage::Reconstruction& rec, const coverage::SampleReconstruction& per_sample) {
  const auto& audit_t = t.audit;
  const auto& recon_t = t.recon;
  const auto& sets_t = t.sets;
  const auto& ratios = t.ratios;
  nlohmann::ordered_json j;
  j["scene"] = path;
  j["samples"] = target.size();
  j["resolution_m"] = target.resolution_m;
  j["cameras"] = cams;
  j["agl_m"] = o.agl_m;
  j["dmax_m"] = ro.dmax_m;
  j["audit_s_median"] = median(audit_t);
  j["recon_s_median"] = median(recon_t);
  j["sets_s_median"] = median(sets_t);
  j["extra_cost_ratio"] = median(recon_t) / median(audit_t);
  j["extra_cost_ratio_median_of_runs"] = median(ratios);
  j["share_at_target"] = rec.share_at_target;
  j["mean"] = rec.mean;
  j["views_5plus"] = rec.views_histogram[5];
  j["samples_over_bound"] = rec.samples_over_bound;
  j["blocks"] = rec.graph.blocks.size();
  j["p05"] = rec.p05;
  j["parallax_p50_deg"] = rec.parallax_p50_deg;
  j["links"] = rec.links;
  j["samples_hash"] = fmt::format("{:016x}", samples_hash(per_sample));
  j["threads"] = max_threads();
  j["repeats"] = o.repeats;
  return j;
}

void print_recon(const nlohmann::ordered_json& j, const std::string& path, const coverage::Target& target, std::size_t n_cams,
                 const ReconBenchOptions& o, const coverage::ReconstructionOptions& ro, const ReconTimes& t,
                 const coverage::Reconstruction& rec) {
  const auto& audit_t = t.audit;
  const auto& recon_t = t.recon;
  const auto& sets_t = t.sets;
  const auto& ratios = t.ratios;
  std::printf("%s: %zu samples at %.2f m, survey of %zu nadir frustum cameras at %.0f m (80/70 %% overlap), dmax %.0f m\n",
              path.c_str(), target.size(), target.resolution_m, n_cams, o.agl_m, ro.dmax_m);
  std::printf(
      "  audit %.3f s, reconstructability %.3f s (of which visible sets %.3f s; medians of %d): extra cost %.2fx the audit "
      "(median of runs %.2fx)\n",
      median(audit_t), median(recon_t), median(sets_t), o.repeats, j["extra_cost_ratio"].get<double>(), median(ratios));
  std::printf(
      "  q >= %.2f on %.1f %% of the area, mean %.2f, 5+ views %.1f %%, %zu samples bounded, %zu block(s), %zu links, %d "
      "threads\n",
      ro.target, 100 * rec.share_at_target, rec.mean, 100 * rec.views_histogram[5], rec.samples_over_bound,
      rec.graph.blocks.size(), rec.links, max_threads());
  std::printf("  per-sample values hash %s (p05 %.17g, parallax p50 %.17g deg)\n", j["samples_hash"].get<std::string>().c_str(),
              rec.p05, rec.parallax_p50_deg);
}

}  // namespace

void run_recon_bench(const ReconBenchOptions& o) {
  if (o.repeats < 1) throw_usage_error("--repeats must be at least 1");
  if (!(o.agl_m > 0)) throw_usage_error("--recon-agl must be positive");
  const std::string path = o.mesh.empty() ? std::string("meshes/city_small.obj") : o.mesh;
  const scene::Scene sc = mesh_scene(io::load_mesh(path).mesh);
  const coverage::Target target = raster_target(sc, o.resolution_m);
  coverage::VisibilityOptions vo;
  vo.frustum = camera::FrustumCamera{};
  const std::vector<camera::Pose> cams = survey(sc.bounds(), *vo.frustum, o.agl_m, 0.8, 0.7);
  coverage::ReconstructionOptions ro;
  ro.dmax_m = coverage::default_reconstruction_dmax(sc, cams, vo);
  const coverage::VisibilityKernel kernel(sc, target, vo);
  coverage::CoverageResult result;
  coverage::Reconstruction rec;
  coverage::SampleReconstruction per_sample;
  ReconTimes t;
  auto& audit_t = t.audit;
  auto& recon_t = t.recon;
  auto& ratios = t.ratios;
  auto& sets_t = t.sets;
  for (int r = 0; r < o.repeats; ++r) {
    audit_t.push_back(seconds_of([&] {
      result = kernel.accumulate(cams);
      (void)coverage::compute_metrics(target, result);
    }));
    recon_t.push_back(seconds_of([&] {
      coverage::ReconstructionAccumulator acc(cams, vo, ro);
      per_sample = acc.add(sc, target);
      rec = acc.finish();
    }));
    ratios.push_back(recon_t.back() / audit_t.back());
    // Of which: the visible sets alone (the second trace of the cameras).
    sets_t.push_back(seconds_of([&] { (void)kernel.visible_sets(cams); }));
  }
  const auto j = recon_json(path, target, cams.size(), o, ro, t, rec, per_sample);
  if (o.json) return print_json_line(j);
  print_recon(j, path, target, cams.size(), o, ro, t, rec);
}

}  // namespace vantage::bench
