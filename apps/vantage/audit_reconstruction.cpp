#include "audit_reconstruction.hpp"

#include <fmt/core.h>

#include <algorithm>

#include "options.hpp"
#include "vantage/core/error.hpp"
#include "vantage/report/text.hpp"

namespace vantage::cli {

void ReconOptions::validate() const {
  if (!on && (dmax_m || target)) throw_usage_error("--recon-dmax and --recon-target need --reconstructability");
  coverage::ReconstructionOptions r;
  r.dmax_m = dmax_m.value_or(1.0);
  if (target) r.target = *target;
  r.validate();
  if (!on && (reach_rays || reach_zmin_m || reach_incidence_deg))
    throw_usage_error("--reach-rays, --reach-zmin and --reach-incidence need --reconstructability");
  coverage::ReachabilityOptions reach;
  reach.dmax_m = 1.0;
  if (reach_rays) reach.rays = *reach_rays;
  if (reach_zmin_m) reach.zmin_m = *reach_zmin_m;
  if (reach_incidence_deg) reach.max_incidence_deg = *reach_incidence_deg;
  reach.validate();
}

void add_recon_options(CLI::App* sub, ReconOptions& o) {
  sub->add_flag("--reconstructability", o.on,
                "Score every sample for photogrammetry (Smith et al. 2018's view-pair heuristic), predict the blocks a "
                "structure-from-motion run would produce: coverage.json \"reconstruction\", reconstructability.png");
  sub->add_option("--recon-dmax", o.dmax_m,
                  "Range beyond which a view does not count for reconstructability, metres (default: twice the median "
                  "camera height over the surface, along the optical axis)");
  sub->add_option("--recon-target", o.target, "Reconstructability q a sample needs to count as reconstructed (default 1)");
  sub->add_option("--reach-rays", o.reach_rays,
                  "Directions traced from each unseen sample to tell unreachable from missed (with --reconstructability; "
                  "default 64)");
  sub->add_option("--reach-zmin", o.reach_zmin_m,
                  "Least height above the surface below it of a viewpoint that counts for reachability, metres (default 4)");
  sub->add_option("--reach-incidence", o.reach_incidence_deg,
                  "Greatest angle off a sample's normal of a viewpoint that counts for reachability, degrees (default 75, "
                  "at most --max-incidence)");
}

coverage::ReachabilityOptions AuditReconstruction::reach_options(const coverage::ReconstructionOptions& r,
                                                                 const coverage::VisibilityOptions& vis) const {
  coverage::ReachabilityOptions reach;
  reach.dmax_m = r.dmax_m, reach.seed = o_.seed;
  if (o_.reach_rays) reach.rays = *o_.reach_rays;
  if (o_.reach_zmin_m) reach.zmin_m = *o_.reach_zmin_m;
  reach.max_incidence_deg = std::min(o_.reach_incidence_deg.value_or(reach.max_incidence_deg), vis.max_incidence_deg);
  reach.validate();
  return reach;
}

coverage::ReconstructionOptions AuditReconstruction::options(const site::Site& site, const coverage::Audit& audit,
                                                             const coverage::VisibilityOptions& vis) {
  coverage::ReconstructionOptions r;
  if (o_.target) r.target = *o_.target;
  if (o_.dmax_m) {
    r.dmax_m = *o_.dmax_m;
    dmax_source_ = "--recon-dmax";
  } else {
    r.dmax_m = coverage::default_reconstruction_dmax(site.scene, coverage::posed_cameras(audit), vis);
    dmax_source_ = "default: twice the median camera height over the surface along the optical axis";
    if (!(r.dmax_m > 0.0))
      throw_usage_error("--reconstructability: no camera is above the surface, so --recon-dmax has no default; give it");
  }
  r.validate();
  return r;
}

void AuditReconstruction::run(const site::Site& site, const coverage::Audit& audit, const coverage::Target& target,
                              const coverage::VisibilityOptions& vis) {
  if (!o_.on) return;
  const coverage::ReconstructionOptions r = options(site, audit, vis);
  coverage::ReconstructionAccumulator acc(coverage::posed_cameras(audit), vis, r);
  samples_ = acc.add(site.scene, target);
  result_ = acc.finish();
  coverage::ReachabilityAccumulator reach(reach_options(r, vis));
  reach_samples_ = reach.add(site.scene, target, audit.result.count);
  reach_ = reach.result();
}

void AuditReconstruction::run_tiled(const site::Site& site, const coverage::Audit& audit,
                                    const coverage::SamplingOptions& sampling, const coverage::VisibilityOptions& vis) {
  if (!o_.on) return;
  const coverage::ReconstructionOptions r = options(site, audit, vis);
  // Each band's unseen samples are those no camera's visible set holds (the trace's count of 0).
  coverage::ReachabilityAccumulator reach(reach_options(r, vis));
  const auto classify = [&](const coverage::Target& band, const coverage::VisibleSets& sets) {
    std::vector<std::uint8_t> seen(band.size(), 0);
    for (const std::uint32_t id : sets.ids) seen[id] = 1;
    reach.add(site.scene, band, seen);
  };
  result_ = coverage::reconstruct_tiled(site.scene, sampling, audit.tiling->rows_per_tile, coverage::posed_cameras(audit), vis, r,
                                        classify);
  reach_ = reach.result();
}

void AuditReconstruction::attach(report::AuditFiles& files) const {
  if (!result_) return;
  files.reconstruction = &*result_;
  files.recon_samples = samples_ ? &*samples_ : nullptr;
  files.recon_dmax_source = dmax_source_;
  files.reachability = reach_ ? &*reach_ : nullptr;
  files.reach_samples = reach_samples_.empty() ? nullptr : &reach_samples_;
}

void AuditReconstruction::print(bool quiet) const {
  if (!result_) return;
  const coverage::Reconstruction& r = *result_;
  const auto& v = r.views_histogram;
  if (!quiet)
    fmt::print(
        "reconstructability: q >= {:.2f} on {} of the area (mean {:.2f}, p05 {:.2f}); views 0/1/2/3/4/5+: "
        "{:.0f}/{:.0f}/{:.0f}/{:.0f}/{:.0f}/{:.0f} %; median parallax {:.1f} deg; dmax {:.0f} m ({})\n",
        r.options.target, report::percent_text(r.share_at_target), r.mean, r.p05, 100 * v[0], 100 * v[1], 100 * v[2], 100 * v[3],
        100 * v[4], 100 * v[5], r.parallax_p50_deg, r.options.dmax_m,
        dmax_source_ == "--recon-dmax" ? "--recon-dmax" : "default");
  if (reach_ && !quiet)
    fmt::print(
        "unseen: {}: {} unreachable from any viewpoint {:.0f} m+ over the surface within {:.0f} m and {:.0f} deg of the "
        "normal, {} missed by this plan ({} rays a sample)\n",
        report::area_text(reach_->unseen_area_m2), report::area_text(reach_->unreachable_area_m2), reach_->options.zmin_m,
        reach_->options.dmax_m, reach_->options.max_incidence_deg, report::area_text(reach_->missed_area_m2),
        reach_->options.rays);
  std::size_t linked = 0;
  for (const auto& b : r.graph.blocks) linked += b.size();
  if (!quiet)
    fmt::print(
        "predicted blocks: {} ({} cameras linked; {} see no target within dmax, {} see some but link to none), {} weak "
        "link{}\n",
        r.graph.blocks.size(), linked, r.blind_cameras, r.graph.unlinked.size() - r.blind_cameras, r.graph.weak_links.size(),
        r.graph.weak_links.size() == 1 ? "" : "s");
  if (r.graph.blocks.size() > 1)
    warn(
        fmt::format("the photos fall into {} blocks that a structure-from-motion run would likely reconstruct apart; "
                    "see \"block_cameras\" in coverage.json",
                    r.graph.blocks.size()));
}

}  // namespace vantage::cli
