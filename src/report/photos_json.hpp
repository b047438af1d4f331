#pragma once
// coverage.json's `photos` and `flown` sections (audit --photos; with --plan as well).
#include <nlohmann/json.hpp>

#include <span>
#include <vector>

#include "vantage/camera/frustum.hpp"
#include "vantage/coverage/flown.hpp"
#include "vantage/site/photo_source.hpp"

namespace vantage::report::detail {

/// {"source", "used": [{file, x, y, z, yaw_deg, pitch_deg, roll_deg, yaw_source…, time, source}],
/// "skipped": [{file, why}], "skipped_counts"}; `poses` are the traced cameras' (the photos first).
nlohmann::ordered_json photos_json(const site::LoadedPhotos& photos, std::span<const camera::PoseRecord> poses);

/// {"match_distance_m", "coverage_planned", "coverage_flown", "lost_area_m2", "gained_area_m2",
/// "missing_photos": [{planned, x, y, z}], "extra_photos": [file…], "offsets": [{planned, file, …}]}.
nlohmann::ordered_json flown_json(const coverage::FlownComparison& flown, const site::LoadedPhotos& photos);

}  // namespace vantage::report::detail
