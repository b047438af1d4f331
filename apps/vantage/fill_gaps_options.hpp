#pragma once
// `vantage plan fill-gaps`'s options and its run over a loaded site, shared with `vantage batch`
// (cmd_batch.cpp), which loads the site once for many rows.
#include <CLI/CLI.hpp>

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
  bool batch_row = false;  ///< a row of vantage batch: the batch prints one line per row
};

/// Declares every option of `vantage plan fill-gaps` on `sub` (the site's too unless `site_options` is false).
void add_fill_gaps_options(CLI::App* sub, FillGapsOptions& o, bool site_options = true);

/// Fill-gaps on a loaded site (loaded from o.site), as `vantage plan fill-gaps` runs it; the outcome
/// is the filled plan's audited coverage. Throws what the command fails with.
CommandOutcome run_fill_gaps_on(const FillGapsOptions& o, const site::Site& site);

}  // namespace vantage::cli
