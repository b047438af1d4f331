#pragma once
// The photo side of `vantage audit --photos` (what was flown): its options, the camera the
// photos describe, and what it prints. cmd_audit.cpp runs the audits.
#include <CLI/CLI.hpp>

#include <optional>
#include <string>
#include <vector>

#include "options.hpp"
#include "vantage/camera/frustum.hpp"
#include "vantage/coverage/flown.hpp"
#include "vantage/coverage/plan_cameras.hpp"
#include "vantage/io/atomic_file.hpp"
#include "vantage/plan/refly.hpp"
#include "vantage/site/photo_source.hpp"
#include "vantage/site/plan_source.hpp"

namespace vantage::cli {

/// --photos --photos-glob --photo-altitude --match-distance (--home is the plan options').
void add_photo_options(CLI::App* sub, site::PhotoInputs& photos, double& match_distance_m);

/// Usage checks before any work: photos are posed frustum cameras, so without --camera the
/// model becomes frustum; --tiled and --cameras are refused with --photos, and --out-plan (the
/// re-fly plan) without a plan. `camera_given`: --camera was on the command line.
void check_photo_options(CameraChoice& camera, bool camera_given, bool tiled, bool cameras_given, bool out_plan_without_plan,
                         double match_distance_m);

/// The frustum from the photos' EXIF where --focal, --sensor, --image, --orientation,
/// --camera-preset did not set it; prints what it used (unless quiet) and warns about what
/// the photos do not state.
void apply_photo_camera(const site::LoadedPhotos& photos, const CameraChoice& camera, coverage::VisibilityOptions& vis,
                        bool quiet);

/// The photos line, the notes, and one warning per kind of skipped photo with its count.
void print_photos(const site::LoadedPhotos& photos, bool quiet);

/// The planned-vs-flown lines.
void print_flown(const coverage::FlownComparison& flown);

/// --photos --out-plan F: the re-fly of what the flight lost (plan::plan_refly), its candidates
/// at the planned cameras' median height above the surface, written into `out` as F in `format`
/// (site::write_refly_plan_staged). Nothing is written when nothing was lost.
plan::ReflyResult stage_refly(io::StagedDirectory& out, const std::string& out_plan, io::PlanFormat format,
                              const site::Site& site, const site::LoadedPlan& plan, const coverage::PlanCameras& planned,
                              const coverage::Target& target, const coverage::AuditSettings& settings,
                              const coverage::FlownComparison& flown);

/// The re-fly line: how many waypoints, how long (at the plan's speed, else `speed_mps`), what they bring back.
void print_refly(const plan::ReflyResult& refly, const std::string& out_plan, std::optional<double> speed_mps);

}  // namespace vantage::cli
