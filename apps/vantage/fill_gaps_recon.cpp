// `vantage plan fill-gaps --objective reconstructability`: the plan's cameras and the greedy of
// plan/recon_fill.hpp, audited before and after with the same reconstructability pass as
// `vantage audit --reconstructability`.
#include <fmt/core.h>

#include <filesystem>
#include <limits>

#include "fill_gaps_options.hpp"
#include "vantage/core/error.hpp"
#include "vantage/coverage/metrics.hpp"
#include "vantage/coverage/sampling.hpp"
#include "vantage/plan/fill_gaps.hpp"
#include "vantage/plan/recon_fill.hpp"
#include "vantage/report/plan_files.hpp"
#include "vantage/report/text.hpp"

namespace vantage::cli {

namespace {

// A waypoint's camera as the plan states it: its yaw and gimbal pitch, else nadir heading north.
camera::Pose pose_of(const Waypoint& w) {
  return {w.position, {w.yaw_deg.value_or(0.0), w.pitch_deg.value_or(-90.0), w.roll_deg.value_or(0.0)}};
}

double audited_share(const site::Site& site, const coverage::Target& target, const coverage::VisibilityOptions& vis,
                     const std::vector<camera::Pose>& poses, const coverage::ReconstructionOptions& ro) {
  coverage::ReconstructionAccumulator acc(poses, vis, ro);
  acc.add(site.scene, target);
  return acc.finish().share_at_target;
}

void print_recon_filled(const report::FillGapsRecord& r, const std::string& out) {
  fmt::print(
      "fill-gaps (reconstructability): {} waypoints had q >= {:.2f} on {} of the area; added {}, now {} (aim {}; {}), "
      "coverage {:.2f} %, route {:.1f} -> {:.1f} m\n",
      r.count_before, r.recon_target, report::percent_text(r.recon_share_before), r.added, report::percent_text(r.recon_share),
      report::percent_text(r.target_coverage), r.recon_status, 100.0 * r.coverage, r.route_length_before_m, r.route_length_m);
  if (r.recon_status == "candidates_exhausted")
    warn(fmt::format("share at q >= {:.2f} of {} not reached: no candidate left raises any sample's q", r.recon_target,
                     report::percent_text(r.target_coverage)));
  if (r.recon_status == "stopped_at_budget") warn("share at target not reached: --max-seconds ran out");
  fmt::print("wrote {}/waypoints.csv, fill_gaps.json, coverage.png\n", out);
}

}  // namespace

void validate_recon_fill(const FillGapsOptions& o) {
  if (o.objective != "reconstructability") {
    const bool recon_given = o.recon_dmax_m || o.recon_target || o.pitch_candidates_deg != std::vector<double>{0.0};
    if (recon_given) throw_usage_error("--pitch-candidates, --recon-dmax and --recon-target need --objective reconstructability");
    return;
  }
  plan::ReconFillParams p;
  p.pitch_candidates_deg = o.pitch_candidates_deg;
  p.recon.dmax_m = o.recon_dmax_m.value_or(1.0);
  if (o.recon_target) p.recon.target = *o.recon_target;
  p.validate(o.visibility.frustum.has_value());
}

CommandOutcome fill_site_recon(const FillGapsOptions& o, Run& run, const plan::VantageSetParams& params, const site::Site& site) {
  const site::LoadedPlan plan = site::load_plan(o.plan, site);
  const coverage::Target target = coverage::build_site_target(site);
  const coverage::VisibilityKernel kernel(site.scene, target, o.visibility);
  std::vector<camera::Pose> poses;
  for (const auto& w : plan.waypoints) poses.push_back(pose_of(w));
  plan::ReconFillParams rp;
  rp.candidates = params.candidates;
  rp.pitch_candidates_deg = o.pitch_candidates_deg;
  if (o.recon_target) rp.recon.target = *o.recon_target;
  rp.recon.dmax_m = o.recon_dmax_m ? *o.recon_dmax_m : coverage::default_reconstruction_dmax(site.scene, poses, o.visibility);
  if (!(rp.recon.dmax_m > 0.0))
    throw_usage_error(
        "--objective reconstructability: no waypoint is above the surface, so --recon-dmax has no default; give it");
  rp.target_share = params.cover.target_fraction;
  rp.budget = run.budget;
  const plan::ReconFillResult g = plan::plan_recon_fill(kernel, site.scene, site.area, poses, rp);
  // The filled plan: the added cameras inserted where the route grows least, with their attitudes.
  plan::FillGapsResult r;
  r.route = plan.positions();
  r.length_before_m = plan::route_length(r.route, o.closed);
  std::vector<Vec3> extra;
  for (const auto& p : g.added) extra.push_back(p.position), r.added_attitudes.push_back(p.attitude);
  r.origin = plan::insert_cheapest(r.route, extra, o.closed);
  r.added = extra.size();
  r.length_after_m = plan::route_length(r.route, o.closed);
  r.vantage.candidates.positions.resize(g.candidates);  // fill_gaps.json "candidates": the poses traced
  std::vector<camera::Pose> after(r.route.size());
  for (std::size_t k = 0; k < r.route.size(); ++k)
    after[k] = r.origin[k] >= 0 ? poses[static_cast<std::size_t>(r.origin[k])]
                                : camera::Pose{r.route[k], r.added_attitudes[static_cast<std::size_t>(-r.origin[k] - 1)]};
  r.coverage_before = coverage::compute_metrics(target, kernel.accumulate(poses)).coverage;
  const coverage::CoverageResult audit = kernel.accumulate(after);
  const coverage::CoverageMetrics m = coverage::compute_metrics(target, audit);
  r.planned_coverage = m.coverage;
  report::FillGapsFiles files{&site,    &target,    &o.visibility, &plan, &r, &audit, m.coverage, params.cover.target_fraction,
                              o.closed, run.started};
  report::FillGapsRecon recon;
  recon.target = rp.recon.target, recon.dmax_m = rp.recon.dmax_m;
  recon.share_before = audited_share(site, target, o.visibility, poses, rp.recon);
  recon.share = audited_share(site, target, o.visibility, after, rp.recon);
  recon.status = plan::recon_fill_status_name(g.status);
  const auto record = report::write_fill_gaps_files(run.out, files, &recon);
  run.commit();
  if (!o.batch_row) print_recon_filled(record, o.run.out);
  CommandOutcome out;
  out.coverage = m.coverage, out.covered_area_m2 = m.covered_area_m2, out.holes = m.hole_count;
  out.gsd_p95_cm = m.covered_samples > 0 ? m.gsd_p95_cm : std::numeric_limits<double>::quiet_NaN();
  return out;
}

}  // namespace vantage::cli
