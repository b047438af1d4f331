#pragma once
// The photo side of `vantage audit --photos` (what was flown): its options, the camera the
// photos describe, and what it prints. cmd_audit.cpp runs the audits.
#include <CLI/CLI.hpp>

#include <string>
#include <vector>

#include "options.hpp"
#include "vantage/camera/frustum.hpp"
#include "vantage/coverage/flown.hpp"
#include "vantage/site/photo_source.hpp"

namespace vantage::cli {

/// --photos --photos-glob --photo-altitude --match-distance (--home is the plan options').
void add_photo_options(CLI::App* sub, site::PhotoInputs& photos, double& match_distance_m);

/// Usage checks before any work: photos are posed frustum cameras, so without --camera the
/// model becomes frustum; --tiled, --cameras and --out-plan are refused with --photos.
/// `camera_given`: --camera was on the command line.
void check_photo_options(CameraChoice& camera, bool camera_given, bool tiled, bool cameras_given, const std::string& out_plan,
                         double match_distance_m);

/// The frustum from the photos' EXIF where --focal, --sensor, --image, --orientation,
/// --camera-preset did not set it; prints what it used (unless quiet) and warns about what
/// the photos do not state.
void apply_photo_camera(const site::LoadedPhotos& photos, const CameraChoice& camera, coverage::VisibilityOptions& vis, bool quiet);

/// The photos line, the notes, and one warning per kind of skipped photo with its count.
void print_photos(const site::LoadedPhotos& photos, bool quiet);

/// The planned-vs-flown lines.
void print_flown(const coverage::FlownComparison& flown);

}  // namespace vantage::cli
