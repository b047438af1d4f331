#pragma once
// `vantage optimize`'s options and its run over a loaded site, shared with `vantage batch`
// (cmd_batch.cpp), which loads the site once for many rows.
#include <CLI/CLI.hpp>

#include <string>

#include "options.hpp"
#include "vantage/coverage/visibility.hpp"
#include "vantage/optimize/altitude_params.hpp"
#include "vantage/site/plan_source.hpp"
#include "vantage/site/site.hpp"

namespace vantage::cli {

struct OptimizeOptions {
  site::SiteInputs site;
  site::PlanInputs plan;
  coverage::VisibilityOptions visibility;
  optimize::AltitudeParams params;
  RunOptions run;
  std::string hillshade = "auto";
  std::string objective = "gsd-mean";
  bool batch_row = false;  ///< a row of vantage batch: the batch prints one line per row
};

/// Declares every option of `vantage optimize` on `sub` (the site's too unless `site_options` is false).
void add_optimize_options(CLI::App* sub, OptimizeOptions& o, bool site_options = true);

/// The optimization on a loaded site (loaded from o.site), as `vantage optimize` runs it; the
/// outcome is the optimized plan's coverage. Throws what `vantage optimize` fails with.
CommandOutcome run_optimize_on(const OptimizeOptions& o, const site::Site& site);

}  // namespace vantage::cli
