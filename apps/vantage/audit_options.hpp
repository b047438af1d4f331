#pragma once
// `vantage audit`'s options and its run over a loaded site, shared with `vantage batch`, which
// loads the site once and audits many plans on it (cmd_batch.cpp).
#include <CLI/CLI.hpp>

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "audit_photos.hpp"
#include "audit_reconstruction.hpp"
#include "options.hpp"
#include "sight_options.hpp"
#include "vantage/coverage/audit.hpp"
#include "vantage/coverage/flown.hpp"
#include "vantage/site/photo_source.hpp"
#include "vantage/site/plan_source.hpp"
#include "vantage/site/site.hpp"

namespace vantage::cli {

struct AuditOptions {
  site::SiteInputs site;
  site::PlanInputs plan;
  coverage::AuditSettings audit;
  CameraChoice camera;
  RunOptions run;
  std::string out_plan;
  std::string plan_format;
  std::string hillshade = "auto";
  bool samples_csv = false;
  std::string gcps, gcps_crs;                                   ///< --gcps FILE, --gcps-crs CRS
  std::vector<std::string> cameras;                             ///< --cameras waypoints|events|along-track STEP
  std::optional<double> speed_mps;                              ///< --speed, for time-triggered cameras
  bool tiled = false;                                           ///< --tiled: trace the raster in tiles that fit --max-memory
  int tile_rows = 0;                                            ///< --tile-rows N: tiles of N rows (implies --tiled)
  std::optional<double> video_step_m;                           ///< --video-step, frame spacing on the plan's video stretches
  site::PhotoInputs photos;                                     ///< --photos: audit what was flown (photo_audit.cpp)
  double match_distance_m = coverage::kDefaultMatchDistance_m;  ///< --match-distance, planned vs flown
  const CLI::Option* camera_option = nullptr;                   ///< --camera, to know whether it was given
  bool batch_row = false;  ///< a row of vantage batch: the batch prints one line per row instead of the result lines
  SightOptions sight;      ///< --pilot, --gcs, --rth-altitude …
  ReconOptions recon;      ///< --reconstructability, --recon-dmax, --recon-target
};

/// Declares every option of `vantage audit` on `sub` (the site's too unless `site_options` is false:
/// a batch gives the site once).
void add_audit_options(CLI::App* sub, AuditOptions& o, bool site_options = true);

/// The audit on a loaded site (`site` loaded from o.site), as `vantage audit` runs it: validates
/// o, writes o.run.out's files, prints unless o.run.quiet. Throws what `vantage audit` fails with.
CommandOutcome run_audit_on(const AuditOptions& o, const site::Site& site);

}  // namespace vantage::cli
