// vantage optimize: refine a plan's waypoint altitudes against measured, occlusion-aware coverage
// (x, y fixed), and compare with the uniform-height and paper-rule baselines.
#include <unistd.h>

#include <nlohmann/json.hpp>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>

#include "commands.hpp"
#include "common_options.hpp"
#include "plan_inputs.hpp"
#include "vantage/core/error.hpp"
#include "vantage/core/parallel.hpp"
#include "vantage/io/atomic_file.hpp"
#include "vantage/io/waypoints_csv.hpp"
#include "vantage/optimize/altitude_optimizer.hpp"
#include "vantage/optimize/baselines.hpp"
#include "vantage/optimize/plan_evaluation.hpp"
#include "vantage/report/georaster.hpp"
#include "vantage/report/heatmap.hpp"

namespace vantage::cli {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

struct OptimizeOptions {
  SceneInputs scene;
  CameraInputs camera;
  TargetInputs target;
  PlanInputs plan;
  optimize::AltitudeParams params;
  std::string out;
  std::string hillshade = "auto";
  int threads = 0;
  bool quiet = false;
};

json metrics_json(const optimize::PlanEvaluation& e) {
  return {{"coverage", e.coverage},
          {"covered_area_m2", e.covered_area_m2},
          {"mean_height_above_surface_m", e.mean_height_above_surface_m},
          {"max_height_above_surface_m", e.max_height_above_surface_m},
          {"mean_gsd_cm", e.mean_gsd_cm},
          {"gsd_ratio", e.gsd_ratio},
          {"constraint_violations", e.violations}};
}

const char* kind_name(optimize::Violation::Kind k) {
  switch (k) {
    case optimize::Violation::Kind::kBelowMin: return "below_zmin";
    case optimize::Violation::Kind::kAboveMax: return "above_zmax";
    case optimize::Violation::Kind::kClearance: return "clearance";
    case optimize::Violation::Kind::kSeparation: return "separation";
  }
  return "unknown";
}

// Every output is written into a staging directory beside --out and moved into place only when
// all of them are complete, so that an error leaves no partial result (nor a new empty --out).
class StagedOutput {
 public:
  explicit StagedOutput(const std::string& out) : out_(out) {
    fs::path parent = fs::absolute(out_).parent_path();
    stage_ = parent / ("." + fs::path(out_).filename().string() + ".optimize-" + std::to_string(::getpid()));
    fs::remove_all(stage_);
    io::ensure_directory(stage_.string());
  }
  ~StagedOutput() {
    std::error_code ec;
    fs::remove_all(stage_, ec);
  }
  StagedOutput(const StagedOutput&) = delete;
  StagedOutput& operator=(const StagedOutput&) = delete;
  std::string path(const std::string& name) {
    names_.push_back(name);
    return (stage_ / name).string();
  }
  void commit() {
    io::ensure_directory(out_);
    for (const auto& n : names_) {
      std::error_code ec;
      fs::rename(stage_ / n, fs::path(out_) / n, ec);
      if (ec) throw_io_error((fs::path(out_) / n).string(), "cannot move the result into place: " + ec.message());
    }
  }

 private:
  std::string out_;
  fs::path stage_;
  std::vector<std::string> names_;
};

void run_optimize(const OptimizeOptions& o) {
  const auto t0 = std::chrono::steady_clock::now();
  if (o.threads < 0) throw_usage_error("--threads must be 0 (all cores) or positive");
  o.params.validate();
  ThreadLimit limit(o.threads);
  const auto vis = visibility_options(o.camera);
  if (fs::exists(o.out) && !fs::is_directory(o.out)) throw_usage_error("--out " + o.out + " exists and is not a directory");
  if (o.plan.waypoints.empty() == o.plan.plan.empty()) throw_usage_error("give exactly one of --waypoints CSV or --plan FILE");

  SceneLoad loaded = load_scene(o.scene, !o.quiet);
  const auto georef = resolve_georeference(o.plan, o.scene, loaded);
  const auto plan = load_plan(o.plan, georef ? &*georef : nullptr, loaded.scene);
  const auto& waypoints = plan.waypoints;
  if (waypoints.empty()) throw Error(ErrorCategory::kInput, "the plan has no waypoints", plan.source);
  const auto sampling = sampling_options(o.target, loaded, georef ? &*georef : nullptr, !o.quiet);
  const auto target = coverage::build_raster_target(loaded.scene, sampling);
  if (!o.quiet)
    std::printf("target: %zu samples on a %d x %d raster at %.3g m\n", target.size(), target.nx, target.ny,
                target.resolution_m);

  std::vector<Vec2> xy;
  std::vector<double> z_before;
  for (const auto& w : waypoints) {
    xy.emplace_back(w.position.x(), w.position.y());
    z_before.push_back(w.position.z());
  }
  const optimize::AltitudeConstraints constraints(loaded.scene, xy, o.params);
  const auto input_violations = constraints.check(z_before);
  for (const auto& v : input_violations)
    if (!o.quiet) std::fprintf(stderr, "vantage: warning: input %s\n", v.message().c_str());

  coverage::VisibilityKernel kernel(loaded.scene, target, vis);
  const auto before = optimize::evaluate_plan(kernel, constraints, z_before);
  const auto paper = optimize::paper_rule_baseline(target, constraints, vis.cone);
  const auto paper_eval = optimize::evaluate_plan(kernel, constraints, paper.z);

  auto result = optimize::optimize_altitudes(kernel, constraints, z_before, {paper.z});
  auto after = optimize::evaluate_plan(kernel, constraints, result.z);
  auto uniform = optimize::uniform_baseline(kernel, constraints, after.coverage);
  auto uniform_eval = optimize::evaluate_plan(kernel, constraints, uniform.z);
  int runs = 1;
  // The uniform height is the lowest reaching the optimum's coverage, so it may overshoot it by
  // one step of its coverage curve; the optimizer then runs once more with it as a plan to reach.
  if (uniform_eval.coverage > after.coverage && uniform_eval.violations == 0) {
    const auto again = optimize::optimize_altitudes(kernel, constraints, z_before, {paper.z, uniform.z});
    ++runs;
    const auto again_eval = optimize::evaluate_plan(kernel, constraints, again.z);
    if (again_eval.coverage >= after.coverage) {
      const std::uint64_t evals = result.evaluations + again.evaluations;
      const double secs = result.seconds + again.seconds;
      result = again;
      result.evaluations = evals;
      result.seconds = secs;
      after = again_eval;
      uniform = optimize::uniform_baseline(kernel, constraints, after.coverage);
      uniform_eval = optimize::evaluate_plan(kernel, constraints, uniform.z);
    }
  }

  // ---- outputs (all staged)
  StagedOutput stage(o.out);
  std::vector<Waypoint> optimized = waypoints;
  for (std::size_t i = 0; i < optimized.size(); ++i) optimized[i].position.z() = result.z[i];
  io::write_waypoints_csv(stage.path("optimized.csv"), optimized);
  std::string plan_out;
  if (plan.plan && plan.plan->source_format && *plan.plan->source_format != io::PlanFormat::kLocalCsv) {
    std::string ext = fs::path(plan.source).extension().string();
    plan_out = ext == ".csv" ? "optimized_plan.csv" : "optimized" + ext;
    const io::FlightPlan out_plan = io::plan_from_waypoints(optimized, &*plan.plan, georef ? &*georef : nullptr,
                                                            surface_query(loaded.scene), std::nullopt);
    io::write_flight_plan(stage.path(plan_out), out_plan, *plan.plan->source_format);
  }

  const bool shade = o.hillshade == "on" || (o.hillshade == "auto" && loaded.dem.has_value());
  std::optional<std::vector<float>> shading;
  if (shade) shading = report::hillshade(target);
  auto heatmap = [&](const std::string& name, const optimize::PlanEvaluation& e, const std::vector<double>& z,
                     const char* label) {
    report::HeatmapInput hm;
    hm.target = &target;
    hm.count = e.result.count;
    hm.waypoints = optimize::plan_positions(constraints, z);
    hm.hillshade = shading;
    char title[256];
    std::snprintf(title, sizeof title, "%s - %s: coverage %s, mean height %.1f m above the surface",
                  inputs_title(o.scene).c_str(), label, percent_text(e.coverage).c_str(), e.mean_height_above_surface_m);
    hm.title = title;
    report::write_coverage_heatmap(stage.path(name), hm);
  };
  heatmap("before.png", before, z_before, "before");
  heatmap("after.png", after, result.z, "after optimize");

  json j;
  j["inputs"] = loaded.inputs;
  j["inputs"].push_back(plan.source);
  j["status"] = std::string(optimize::status_name(result.status));
  const auto& p = o.params;
  j["parameters"] = {{"zmin_m", p.zmin_m},
                     {"zmax_m", p.zmax_m},
                     {"absolute", p.absolute},
                     {"clearance_m", p.clearance_m},
                     {"separation_m", p.separation_m},
                     {"target_coverage", p.target_coverage ? json(*p.target_coverage) : json(nullptr)},
                     {"max_gsd_ratio", p.max_gsd_ratio ? json(*p.max_gsd_ratio) : json(nullptr)},
                     {"coverage_tolerance", p.coverage_tolerance},
                     {"height_tolerance_m", p.height_tolerance_m},
                     {"seed", p.seed},
                     {"max_evaluations", p.max_evaluations},
                     {"max_seconds", p.max_seconds},
                     {"fov_deg", vis.cone.fov_deg},
                     {"resolution_m", target.resolution_m}};
  j["target_area_m2"] = before.target_area_m2;
  j["samples"] = target.size();
  j["before"] = metrics_json(before);
  j["after"] = metrics_json(after);
  json uj = metrics_json(uniform_eval);
  uj["height_m"] = uniform.height_m;
  uj["reached"] = uniform.reached;
  uj["evaluations"] = uniform.evaluations;
  json pj = metrics_json(paper_eval);
  std::map<std::string, int> lines;
  int capped = 0;
  for (const auto& w : paper.waypoints) {
    ++lines[std::to_string(w.line)];
    capped += w.capped ? 1 : 0;
  }
  pj["lines"] = lines;
  pj["capped_at_zmax"] = capped;
  j["baselines"] = {{"uniform", uj}, {"paper_rule", pj}};
  j["evaluations"] = result.evaluations;
  j["camera_traces"] = result.camera_traces;
  j["rays"] = result.rays;
  j["sweeps"] = result.sweeps;
  j["optimizer_runs"] = runs;
  j["seconds"] = result.seconds;
  j["max_coverage"] = result.max_coverage;
  j["floor_coverage"] = result.floor_coverage;
  j["start"] = result.start;
  j["threads"] = max_threads();
  json wps = json::array();
  for (std::size_t i = 0; i < waypoints.size(); ++i)
    wps.push_back({{"index", i},
                   {"x", xy[i].x()},
                   {"y", xy[i].y()},
                   {"surface_z", constraints.surface_z(i)},
                   {"z_before", z_before[i]},
                   {"z_after", result.z[i]},
                   {"height_before_m", constraints.height_above_surface(i, z_before[i])},
                   {"height_after_m", constraints.height_above_surface(i, result.z[i])},
                   {"z_uniform", uniform.z[i]},
                   {"z_paper_rule", paper.z[i]},
                   {"paper_rule_line", paper.waypoints[i].line}});
  j["waypoints"] = wps;
  j["z_before"] = z_before;
  j["z_after"] = result.z;
  json viol = json::array();
  for (const auto& v : input_violations) {
    json e = {{"waypoint", v.waypoint}, {"kind", kind_name(v.kind)}, {"value_m", v.value_m}, {"limit_m", v.limit_m},
              {"message", v.message()}};
    if (v.other) e["other"] = *v.other;
    viol.push_back(e);
  }
  j["input_violations"] = viol;
  j["total_seconds"] = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  io::write_file_atomically(stage.path("optimize.json"), [&](std::ostream& os) { os << j.dump(2) << "\n"; });
  stage.commit();

  std::printf("coverage: before %.2f %% -> after %.2f %%; mean height above the surface %.1f -> %.1f m (%s)\n",
              100.0 * before.coverage, 100.0 * after.coverage, before.mean_height_above_surface_m,
              after.mean_height_above_surface_m, std::string(optimize::status_name(result.status)).c_str());
  std::printf("baselines: uniform %.1f m -> %.2f %%, paper_rule mean %.1f m -> %.2f %%\n", uniform.height_m,
              100.0 * uniform_eval.coverage, paper_eval.mean_height_above_surface_m, 100.0 * paper_eval.coverage);
  std::printf("%llu evaluations, %llu rays in %.2f s; input violations: %zu\n",
              static_cast<unsigned long long>(result.evaluations), static_cast<unsigned long long>(result.rays),
              result.seconds, input_violations.size());
  std::printf("wrote %s/optimized.csv, optimize.json, before.png, after.png%s%s\n", o.out.c_str(),
              plan_out.empty() ? "" : ", ", plan_out.c_str());
}

}  // namespace

void setup_optimize(CLI::App& app) {
  auto opt = std::make_shared<OptimizeOptions>();
  auto* sub = app.add_subcommand("optimize", "Refine waypoint altitudes (x, y fixed) against measured coverage");
  add_scene_options(sub, opt->scene);
  add_plan_options(sub, opt->plan);
  sub->add_option("--out", opt->out, "Output directory (optimized.csv, optimize.json, before.png, after.png)")->required();
  add_camera_options(sub, opt->camera);
  add_target_options(sub, opt->target);
  auto& p = opt->params;
  sub->add_option("--zmin", p.zmin_m, "Lowest altitude, metres above the surface under each waypoint (default 10)");
  sub->add_option("--zmax", p.zmax_m, "Highest altitude, metres above the surface (default 120, the 400 ft limit)");
  sub->add_flag("--absolute", p.absolute, "--zmin/--zmax are local z, not heights above the surface");
  sub->add_option("--clearance", p.clearance_m, "C2: minimum distance from every surface, metres (default 5; 0 = off)");
  sub->add_option("--separation", p.separation_m, "C1: minimum distance between waypoints, metres (default 5; 0 = off)");
  sub->add_option("--target-coverage", p.target_coverage,
                  "Minimise the mean height subject to coverage >= F (0 < F <= 1); default: maximise coverage");
  sub->add_option("--coverage-tolerance", p.coverage_tolerance,
                  "Coverage difference counted as equal when lowering heights (fraction, default 0.001)");
  sub->add_option("--max-gsd-ratio", p.max_gsd_ratio, "Keep the worst over the best GSD of seen samples <= K");
  sub->add_option("--seed", p.seed, "Seed of the multi-start probes (default 1)");
  sub->add_option("--max-evaluations", p.max_evaluations, "Stop after this many coverage evaluations (0 = no limit)");
  sub->add_option("--max-seconds", p.max_seconds, "Stop after this many seconds (0 = no limit)");
  sub->add_option("--hillshade", opt->hillshade, "Hillshade under the heatmaps: auto (on for DEMs), on, off")
      ->check(CLI::IsMember({"auto", "on", "off"}));
  sub->add_option("--threads", opt->threads, "Worker threads (default 0 = all cores)");
  sub->add_flag("-q,--quiet", opt->quiet, "Print only the result lines");
  sub->callback([opt]() { run_optimize(*opt); });
}

}  // namespace vantage::cli
