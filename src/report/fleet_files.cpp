#include "vantage/report/fleet_files.hpp"

#include <fmt/core.h>

#include <cmath>

#include "report/area_histogram.hpp"
#include "report/json_file.hpp"
#include "report/result_readers.hpp"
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

std::uint32_t revisit_bin(float revisit_s, const std::vector<double>& edges) {
  if (!std::isfinite(revisit_s)) return 0;
  std::uint32_t b = 1;
  while (b < edges.size() && revisit_s > edges[b - 1]) ++b;
  return b;
}

namespace {

// fleet.json's keys, one table per run of them in the file's order: the writer puts them, the
// reader gets them.
using F = FleetRecord;
using FA = FleetAircraftRecord;
using RS = coverage::RevisitSummary;
using FC = FleetCurvePoint;
const std::vector<detail::Key<F>> kHeadKeys = {{"uavs", &F::uavs}, {"mode", &F::mode}, {"status", &F::status}};
const std::vector<detail::Key<FA>> kAircraftKeys = {{"uav", &FA::uav},           {"waypoints", &FA::waypoints},
                                                    {"period_s", &FA::period_s}, {"start_offset_s", &FA::start_offset_s},
                                                    {"length_m", &FA::length_m}, {"time_s", &FA::time_s}};
const std::vector<detail::Key<F>> kSeparationKeys = {{"min_separation_m", &F::min_separation_m}, {"horizon_s", &F::horizon_s}};
const std::vector<detail::Key<RS>> kRevisitKeys = {
    {"mean", &RS::mean_s}, {"p50", &RS::p50_s}, {"p95", &RS::p95_s}, {"max", &RS::max_s}};
const std::vector<detail::Key<RS>> kShareKeys = {{"mean_gap_s", &RS::mean_gap_s}, {"seen_share", &RS::seen_share}};
const std::vector<detail::Key<F>> kWithinKeys = {{"revisit_within_s", &F::revisit_within_s},
                                                 {"revisited_within_share", &F::revisited_within_share}};
const std::vector<detail::Key<FC>> kCurveKeys = {{"uavs", &FC::uavs}, {"mode", &FC::mode}, {"p95_s", &FC::p95_s}};

nlohmann::ordered_json fleet_json(const FleetRecord& r) {
  using nlohmann::ordered_json;
  ordered_json j;
  detail::put_keys(j, r, kHeadKeys);
  ordered_json aircraft = ordered_json::array();
  for (const auto& a : r.aircraft) {
    ordered_json row;
    detail::put_keys(row, a, kAircraftKeys);
    aircraft.push_back(std::move(row));
  }
  j["aircraft"] = aircraft;
  detail::put_keys(j, r, kSeparationKeys);
  ordered_json revisit;
  detail::put_keys(revisit, r.revisit, kRevisitKeys);
  j["revisit_s"] = revisit;
  detail::put_keys(j, r.revisit, kShareKeys);
  detail::put_keys(j, r, kWithinKeys);
  if (!r.curve.empty()) {
    ordered_json curve = ordered_json::array();
    for (const auto& c : r.curve) {
      ordered_json point;
      detail::put_keys(point, c, kCurveKeys);
      curve.push_back(std::move(point));
    }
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
  for (std::size_t s = 0; s < f.target->size(); ++s) hm.count[s] = revisit_bin(rv.revisit_s[s], edges);
  double lo = 0.0;
  for (double e : edges) {
    hm.bin_labels.push_back(fmt::format("{:g} - {:g} s", lo, e));
    lo = e;
  }
  hm.legend_heading = "Revisit interval";
  if (f.site->terrain) hm.hillshade = hillshade(*f.target);  // the city or the slopes under the colours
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

FleetRecord fleet_record_from_json(const nlohmann::json& j, const std::string& path) {
  FleetRecord r;
  detail::get_keys(j, r, kHeadKeys, path);
  if (j.contains("aircraft") && j["aircraft"].is_array())
    for (const auto& a : j["aircraft"]) {
      FleetAircraftRecord row;
      detail::get_keys(a, row, kAircraftKeys, path);
      r.aircraft.push_back(std::move(row));
    }
  detail::get_keys(j, r, kSeparationKeys, path);
  if (j.contains("revisit_s")) detail::get_keys(j["revisit_s"], r.revisit, kRevisitKeys, path);
  detail::get_keys(j, r.revisit, kShareKeys, path);
  detail::get_keys(j, r, kWithinKeys, path);
  if (j.contains("uavs_curve") && j["uavs_curve"].is_array())
    for (const auto& c : j["uavs_curve"]) {
      FleetCurvePoint point;
      detail::get_keys(c, point, kCurveKeys, path);
      r.curve.push_back(std::move(point));
    }
  if (j.contains("smallest_uavs") && !j["smallest_uavs"].is_null())
    r.smallest_uavs = detail::field<std::size_t>(j, "smallest_uavs", 0, path);
  return r;
}

FleetRecord read_fleet_json(const std::string& path) { return fleet_record_from_json(detail::read_json_file(path), path); }

}  // namespace vantage::report
