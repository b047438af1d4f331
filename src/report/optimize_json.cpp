#include "vantage/report/optimize_json.hpp"

#include <cmath>
#include <map>

#include "json_file.hpp"
#include "result_readers.hpp"

namespace vantage::report {

using nlohmann::json;
using nlohmann::ordered_json;

namespace {

using F = PlanFigures;
const std::vector<detail::Key<F>> kFigureKeys = {
    {"coverage", &F::coverage},
    {"covered_area_m2", &F::covered_area_m2},
    {"mean_height_above_surface_m", &F::mean_height_above_surface_m},
    {"max_height_above_surface_m", &F::max_height_above_surface_m},
    {"mean_gsd_cm", &F::mean_gsd_cm},
    {"gsd_ratio", &F::gsd_ratio},
    {"constraint_violations", &F::constraint_violations},
};
// The gsd_cm object: numbers only (the generic Key table's string members trip GCC 12's
// maybe-uninitialized analysis on this all-double record).
using G = GsdFigures;
const std::vector<std::pair<const char*, double G::*>> kGsdKeys = {
    {"mean", &G::mean}, {"p50", &G::p50}, {"p95", &G::p95}, {"max", &G::max}};

ordered_json figures_json(const optimize::PlanEvaluation& e) {
  const PlanFigures f = plan_figures(e);
  ordered_json j = ordered_json::object(), g = ordered_json::object();
  detail::put_keys(j, f, kFigureKeys);
  for (const auto& [name, m] : kGsdKeys) g[name] = f.gsd_cm.*m;
  j["gsd_cm"] = g;
  return j;
}

PlanFigures figures_from_json(const json& j, const std::string& path) {
  PlanFigures f;
  detail::get_keys(j, f, kFigureKeys, path);
  if (j.contains("gsd_cm"))
    for (const auto& [name, m] : kGsdKeys) f.gsd_cm.*m = detail::field(j["gsd_cm"], name, f.gsd_cm.*m, path);
  return f;
}

const char* violation_kind_name(optimize::Violation::Kind k) {
  switch (k) {
    case optimize::Violation::Kind::kBelowMin: return "below_zmin";
    case optimize::Violation::Kind::kAboveMax: return "above_zmax";
    case optimize::Violation::Kind::kClearance: return "clearance";
    case optimize::Violation::Kind::kSeparation: return "separation";
  }
  return "unknown";
}

ordered_json parameters_json(const OptimizeContext& c) {
  const auto& p = c.params;
  return {{"zmin_m", p.zmin_m},
          {"zmax_m", p.zmax_m},
          {"absolute", p.absolute},
          {"clearance_m", p.clearance_m},
          {"separation_m", p.separation_m},
          {"target_coverage", p.target_coverage ? ordered_json(*p.target_coverage) : ordered_json(nullptr)},
          {"max_gsd_ratio", p.max_gsd_ratio ? ordered_json(*p.max_gsd_ratio) : ordered_json(nullptr)},
          {"max_gsd_cm", std::isfinite(c.max_gsd_cm) ? ordered_json(c.max_gsd_cm) : ordered_json(nullptr)},
          {"relief_c_m", p.relief_c_m},
          {"coverage_tolerance", p.coverage_tolerance},
          {"height_tolerance_m", p.height_tolerance_m},
          {"seed", p.seed},
          {"max_evaluations", p.max_evaluations},
          {"max_seconds", p.max_seconds},
          {"fov_deg", c.fov_deg},
          {"resolution_m", c.resolution_m}};
}

ordered_json baselines_json(const optimize::AltitudeStudy& s) {
  ordered_json uj = figures_json(s.uniform_eval);
  uj["height_m"] = s.uniform.height_m;
  uj["lowest_height_m"] = s.uniform.lowest_height_m;
  uj["reached"] = s.uniform.reached;
  uj["evaluations"] = s.uniform.evaluations;
  ordered_json pj = figures_json(s.paper_eval);
  std::map<std::string, int> lines;
  int capped = 0;
  for (const auto& w : s.paper.waypoints) {
    ++lines[std::to_string(w.line)];
    capped += w.capped ? 1 : 0;
  }
  pj["lines"] = lines;
  pj["capped_at_zmax"] = capped;
  return {{"uniform", uj}, {"paper_rule", pj}};
}

// optimize.json's waypoint rows: the writer puts these keys, the reader gets them.
using W = OptimizeWaypointRow;
const std::vector<detail::Key<W>> kWaypointKeys = {
    {"index", &W::index},
    {"x", &W::x},
    {"y", &W::y},
    {"surface_z", &W::surface_z},
    {"z_before", &W::z_before},
    {"z_after", &W::z_after},
    {"height_before_m", &W::height_before_m},
    {"height_after_m", &W::height_after_m},
    {"z_uniform", &W::z_uniform},
    {"z_paper_rule", &W::z_paper_rule},
    {"paper_rule_line", &W::paper_rule_line},
};

std::vector<W> waypoint_rows(const optimize::AltitudeStudy& s, const optimize::AltitudeConstraints& c) {
  const auto& zb = s.z_before;
  const auto& za = s.result.z;
  std::vector<W> rows(zb.size());
  for (std::size_t i = 0; i < rows.size(); ++i) {
    W& w = rows[i];
    w.index = i, w.x = c.xy(i).x(), w.y = c.xy(i).y(), w.surface_z = c.surface_z(i);
    w.z_before = zb[i], w.z_after = za[i];
    w.height_before_m = c.height_above_surface(i, zb[i]), w.height_after_m = c.height_above_surface(i, za[i]);
    w.z_uniform = s.uniform.z[i], w.z_paper_rule = s.paper.z[i];
    w.paper_rule_line = static_cast<std::size_t>(s.paper.waypoints[i].line);
  }
  return rows;
}

ordered_json waypoints_json(const optimize::AltitudeStudy& s, const optimize::AltitudeConstraints& c) {
  ordered_json wps = ordered_json::array();
  for (const W& w : waypoint_rows(s, c)) {
    ordered_json row;
    detail::put_keys(row, w, kWaypointKeys);
    wps.push_back(std::move(row));
  }
  return wps;
}

ordered_json violations_json(const std::vector<optimize::Violation>& vs) {
  ordered_json a = ordered_json::array();
  for (const auto& v : vs) {
    ordered_json e = {{"waypoint", v.waypoint},
                      {"kind", violation_kind_name(v.kind)},
                      {"value_m", v.value_m},
                      {"limit_m", v.limit_m},
                      {"message", v.message()}};
    if (v.other) e["other"] = *v.other;
    a.push_back(e);
  }
  return a;
}

}  // namespace

PlanFigures plan_figures(const optimize::PlanEvaluation& e) {
  PlanFigures f{};
  f.coverage = e.coverage;
  f.covered_area_m2 = e.covered_area_m2;
  f.mean_height_above_surface_m = e.mean_height_above_surface_m;
  f.max_height_above_surface_m = e.max_height_above_surface_m;
  f.mean_gsd_cm = e.mean_gsd_cm;
  f.gsd_ratio = e.gsd_ratio;
  f.constraint_violations = e.violations;
  f.gsd_cm = {e.mean_gsd_cm, e.gsd_p50_cm, e.gsd_p95_cm, e.gsd_max_cm};
  return f;
}

void write_optimize_json(const std::string& path, const optimize::AltitudeStudy& s,
                         const optimize::AltitudeConstraints& constraints, const OptimizeContext& c) {
  const auto& r = s.result;
  ordered_json j;
  j["inputs"] = c.inputs;
  j["status"] = std::string(optimize::status_name(r.status));
  j["objective"] = std::string(optimize::objective_name(c.params.objective));
  j["objective_value"] = r.objective_value;
  j["parameters"] = parameters_json(c);
  j["target_area_m2"] = s.before.target_area_m2;
  j["samples"] = c.samples;
  j["before"] = figures_json(s.before);
  j["after"] = figures_json(s.after);
  j["baselines"] = baselines_json(s);
  j["evaluations"] = r.evaluations;
  j["camera_traces"] = r.camera_traces;
  j["rays"] = r.rays;
  j["sweeps"] = r.sweeps;
  j["optimizer_runs"] = s.runs;
  j["seconds"] = r.seconds;
  j["max_coverage"] = r.max_coverage;
  j["floor_coverage"] = r.floor_coverage;
  j["start"] = r.start;
  if (s.recon) {
    const auto figures = [](const optimize::ReconFigures& f) {
      return ordered_json{{"p05_seen", f.p05},
                          {"p05", f.target_p05},
                          {"mean", f.mean},
                          {"share_at_target", f.share_at_target},
                          {"coverage", f.coverage}};
    };
    j["recon_refinement"] = ordered_json{{"dmax_m", s.recon->dmax_m},
                                         {"target", s.recon->target},
                                         {"before", figures(s.recon->before)},
                                         {"after", figures(s.recon->after)},
                                         {"sweeps", s.recon->sweeps},
                                         {"evaluations", s.recon->evaluations},
                                         {"moves", s.recon->moves},
                                         {"stopped_at_budget", s.recon->stopped_at_budget},
                                         {"seconds", s.recon->seconds}};
  }
  j["threads"] = c.threads;
  j["waypoints"] = waypoints_json(s, constraints);
  j["z_before"] = s.z_before;
  j["z_after"] = r.z;
  j["input_violations"] = violations_json(s.input_violations);
  j["total_seconds"] = c.total_seconds;
  detail::write_json_file(path, j);
}

OptimizeSummary optimize_summary_from_json(const nlohmann::json& j, const std::string& path) {
  using detail::field;
  OptimizeSummary s;
  s.status = field(j, "status", s.status, path);
  s.objective = field(j, "objective", s.objective, path);
  if (j.contains("before")) s.before = figures_from_json(j["before"], path);
  if (j.contains("after")) s.after = figures_from_json(j["after"], path);
  if (j.contains("baselines") && j["baselines"].is_object())
    for (const auto& [name, b] : j["baselines"].items()) s.baselines.emplace_back(name, figures_from_json(b, path));
  s.evaluations = field(j, "evaluations", s.evaluations, path);
  s.seconds = field(j, "seconds", s.seconds, path);
  if (j.contains("parameters")) s.target_coverage = detail::optional_number(j["parameters"], "target_coverage", path);
  if (j.contains("waypoints") && j["waypoints"].is_array())
    for (const auto& w : j["waypoints"]) {
      OptimizeWaypointRow row;
      detail::get_keys(w, row, kWaypointKeys, path);
      s.waypoints.push_back(row);
    }
  return s;
}

OptimizeSummary read_optimize_json(const std::string& path) {
  return optimize_summary_from_json(detail::read_json_file(path), path);
}

}  // namespace vantage::report
