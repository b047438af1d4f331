#include "vantage/report/fleet_files.hpp"

#include <fmt/core.h>

#include <cmath>

#include "report/area_histogram.hpp"
#include "report/json_file.hpp"
#include "vantage/report/audit_files.hpp"
#include "vantage/report/georaster.hpp"
#include "vantage/report/heatmap.hpp"
#include "vantage/report/text.hpp"

namespace vantage::report {

std::vector<double> revisit_bin_edges(double max_s) {
  std::vector<double> edges;
  if (!(max_s > 0.0) || !std::isfinite(max_s)) return edges;
  // The count palette has 7 distinct steps: the smallest round step that spans max_s in 7.
  double step = std::pow(10.0, std::floor(std::log10(max_s / 7.0)));
  for (double m : {1.0, 2.0, 5.0, 10.0})
    if (7.0 * m * step >= max_s) {
      step *= m;
      break;
    }
  for (int k = 1; k <= 7; ++k) {
    edges.push_back(k * step);
    if (k * step >= max_s) break;
  }
  return edges;
}

namespace {

nlohmann::ordered_json fleet_json(const FleetRecord& r) {
  using nlohmann::ordered_json;
  ordered_json j;
  j["uavs"] = r.uavs;
  j["mode"] = r.mode;
  j["status"] = r.status;
  ordered_json aircraft = ordered_json::array();
  for (const auto& a : r.aircraft)
    aircraft.push_back({{"uav", a.uav}, {"waypoints", a.waypoints}, {"period_s", a.period_s},
                        {"start_offset_s", a.start_offset_s}, {"length_m", a.length_m}, {"time_s", a.time_s}});
  j["aircraft"] = aircraft;
  j["min_separation_m"] = detail::or_null(r.min_separation_m);
  j["horizon_s"] = r.horizon_s;
  j["revisit_s"] = {{"mean", r.revisit.mean_s}, {"p50", r.revisit.p50_s}, {"p95", r.revisit.p95_s}, {"max", r.revisit.max_s}};
  j["mean_gap_s"] = r.revisit.mean_gap_s;
  j["seen_share"] = r.revisit.seen_share;
  j["revisit_within_s"] = detail::or_null(r.revisit_within_s);
  j["revisited_within_share"] = detail::or_null(r.revisited_within_share);
  if (!r.curve.empty()) {
    ordered_json curve = ordered_json::array();
    for (const auto& c : r.curve) curve.push_back({{"uavs", c.uavs}, {"mode", c.mode}, {"p95_s", c.p95_s}});
    j["uavs_curve"] = curve;
    j["smallest_uavs"] = r.smallest_uavs ? ordered_json(*r.smallest_uavs) : ordered_json(nullptr);
  }
  return j;
}

HeatmapInput revisit_heatmap(const FleetFiles& f) {
  const coverage::RevisitResult& rv = *f.revisit;
  HeatmapInput hm;
  hm.target = f.target;
  const std::vector<double> edges = revisit_bin_edges(f.record.revisit.max_s);
  hm.count.assign(f.target->size(), 0);
  for (std::size_t s = 0; s < f.target->size(); ++s) {
    if (!std::isfinite(rv.revisit_s[s])) continue;
    std::uint32_t b = 1;
    while (b < edges.size() && rv.revisit_s[s] > edges[b - 1]) ++b;
    hm.count[s] = b;
  }
  double lo = 0.0;
  for (double e : edges) {
    hm.bin_labels.push_back(fmt::format("{:g} - {:g} s", lo, e));
    lo = e;
  }
  hm.legend_heading = "Revisit interval";
  const auto& r = f.record;
  hm.title = fmt::format("{} - revisit by {} UAV{} ({}): p95 {:.0f} s, mean {:.0f} s over {:.0f} s", f.site->label, r.uavs,
                         r.uavs > 1 ? "s" : "", r.mode, r.revisit.p95_s, r.revisit.mean_s, r.horizon_s);
  return hm;
}

}  // namespace

void write_fleet_files(io::StagedDirectory& out, const FleetFiles& f) {
  if (f.target->is_raster()) {
    write_coverage_heatmap(out.path("revisit.png"), revisit_heatmap(f), out.path("revisit.map.json"));
    const GeoFrame geo = geo_frame(*f.site);
    if (!geo.crs_wkt.empty())
      write_revisit_geotiff(out.path("revisit.tif"), *f.target, f.revisit->revisit_s, f.revisit->mean_gap_s, geo);
  }
  nlohmann::ordered_json j = fleet_json(f.record);
  // The revisit-interval distribution (area per bin) for the report's plot.
  j["revisit_histogram_s"] = detail::area_histogram(f.revisit->revisit_s, f.target->area_m2, 12);
  detail::write_json_file(out.path("fleet.json"), j);
}

}  // namespace vantage::report
