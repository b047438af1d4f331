// vantage bench --reach [MESH]: the hemisphere test of unreachable vs missed (issue 27 item 4)
// over every sample of a raster, as if the plan had seen nothing (its worst case), against bare
// Embree tracing the same packets with no bookkeeping, in the same run: rays/s, medians.
#include <nlohmann/json.hpp>

#include <cstdio>
#include <string>
#include <vector>

#include "bench.hpp"
#include "bench_support.hpp"
#include "vantage/core/error.hpp"
#include "vantage/core/parallel.hpp"
#include "vantage/coverage/reachability.hpp"
#include "vantage/io/mesh.hpp"

namespace vantage::bench {

namespace {

// The recorded packets traced as recorded, chunk by chunk in parallel (as the test's chunks are).
void trace_bare(const scene::Scene& sc, const coverage::RecordedRays& rec) {
  const std::size_t chunks = rec.chunk_begin.empty() ? 0 : rec.chunk_begin.size() - 1;
  parallel_for(chunks, 1, [&](std::size_t b, std::size_t e) {
    for (std::size_t c = b; c < e; ++c)
      for (std::size_t p = rec.chunk_begin[c]; p < rec.chunk_begin[c + 1]; ++p) {
        scene::RayPacket16 packet = rec.packets[p];
        sc.occluded16(rec.masks[p], packet, false);
      }
  });
}

}  // namespace

void run_reach_bench(const ReachBenchOptions& o) {
  if (o.repeats < 1) throw_usage_error("--repeats must be at least 1");
  coverage::ReachabilityOptions ro;
  ro.dmax_m = o.dmax_m;
  ro.rays = o.rays;
  ro.validate();
  const std::string path = o.mesh.empty() ? std::string("meshes/city_small.obj") : o.mesh;
  const scene::Scene sc = mesh_scene(io::load_mesh(path).mesh);
  const coverage::Target target = raster_target(sc, o.resolution_m);
  const std::vector<std::uint8_t> none(target.size(), 0);
  coverage::RecordedRays rec;
  coverage::Reachability total;
  {
    coverage::ReachabilityAccumulator acc(ro);
    acc.add(sc, target, none, &rec);
    total = acc.result();
  }
  std::vector<double> test_t, bare_t, ratios;
  for (int r = 0; r < o.repeats; ++r) {
    test_t.push_back(seconds_of([&] {
      coverage::ReachabilityAccumulator acc(ro);
      acc.add(sc, target, none);
    }));
    bare_t.push_back(seconds_of([&] { trace_bare(sc, rec); }));
    ratios.push_back(test_t.back() / bare_t.back());
  }
  const double rays = static_cast<double>(total.rays_traced);
  nlohmann::ordered_json j;
  j["scene"] = path;
  j["samples"] = target.size();
  j["resolution_m"] = target.resolution_m;
  j["rays_per_sample"] = ro.rays;
  j["dmax_m"] = ro.dmax_m;
  j["zmin_m"] = ro.zmin_m;
  j["unreachable_share"] = total.unreachable_area_m2 / total.unseen_area_m2;
  j["rays_traced"] = total.rays_traced;
  j["recorded_rays"] = rec.rays;
  j["test_s_median"] = median(test_t);
  j["bare_s_median"] = median(bare_t);
  j["test_rays_per_s"] = rays / median(test_t);
  j["bare_rays_per_s"] = rays / median(bare_t);
  j["overhead_ratio_median_of_runs"] = median(ratios);
  j["threads"] = max_threads();
  j["repeats"] = o.repeats;
  if (o.json) return print_json_line(j);
  std::printf("%s: %zu samples at %.2f m, all taken as unseen; %d directions each within %.0f deg, dmax %.0f m, zmin %.0f m\n",
              path.c_str(), target.size(), target.resolution_m, ro.rays, ro.max_incidence_deg, ro.dmax_m, ro.zmin_m);
  std::printf("  %.2f %% unreachable; %llu rays traced (%.1f a sample: the test stops at the first clear direction)\n",
              100 * j["unreachable_share"].get<double>(), static_cast<unsigned long long>(total.rays_traced),
              rays / static_cast<double>(target.size()));
  std::printf(
      "  hemisphere test %.3f s = %.2f Mrays/s; bare Embree on the same packets %.3f s = %.2f Mrays/s (medians of %d): "
      "%.2fx (median of runs), %d threads\n",
      median(test_t), rays / median(test_t) / 1e6, median(bare_t), rays / median(bare_t) / 1e6, o.repeats, median(ratios),
      max_threads());
}

}  // namespace vantage::bench
