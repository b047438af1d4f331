#pragma once
// `vantage plan fill-gaps`'s options and its run over a loaded site, shared with `vantage batch`
// (cmd_batch.cpp), which loads the site once for many rows.
#include <CLI/CLI.hpp>

#include <optional>
#include <string>
#include <vector>

#include "options.hpp"
#include "vantage/coverage/visibility.hpp"
#include "vantage/plan/vantage_sets.hpp"
#include "vantage/plan/waypoint_planning.hpp"
#include "vantage/site/plan_source.hpp"
#include "vantage/site/site.hpp"

namespace vantage::cli {

struct FillGapsOptions {
  site::SiteInputs site;
  site::PlanInputs plan;
  coverage::VisibilityOptions visibility;
  plan::CandidateOptions candidates;
  RunOptions run;
  bool closed = false;
  /// "coverage" (the set cover, default) or "reconstructability" (plan/recon_fill.hpp).
  std::string objective = "coverage";
  // The reconstructability objective's own options.
  std::vector<double> pitch_candidates_deg{0.0};
  std::optional<double> recon_dmax_m, recon_target;
  CameraChoice camera;     ///< only --camera and --camera-preset are declared here
  bool batch_row = false;  ///< a row of vantage batch: the batch prints one line per row
};

/// Declares every option of `vantage plan fill-gaps` on `sub` (the site's too unless `site_options` is false).
void add_fill_gaps_options(CLI::App* sub, FillGapsOptions& o, bool site_options = true);

/// --objective reconstructability's options checked (or, for the coverage objective, that none
/// of them is given). Throws a usage error naming the option.
void validate_recon_fill(const FillGapsOptions& o);
/// The reconstructability objective on a loaded site (fill_gaps_recon.cpp).
CommandOutcome fill_site_recon(const FillGapsOptions& o, Run& run, const plan::VantageSetParams& params, const site::Site& site);

/// Fill-gaps on a loaded site (loaded from o.site), as `vantage plan fill-gaps` runs it; the outcome
/// is the filled plan's audited coverage. Throws what the command fails with.
CommandOutcome run_fill_gaps_on(const FillGapsOptions& o, const site::Site& site);

}  // namespace vantage::cli
