#include "photos_json.hpp"

namespace vantage::report::detail {

using nlohmann::ordered_json;

ordered_json photos_json(const site::LoadedPhotos& photos, std::span<const camera::PoseRecord> poses) {
  ordered_json used = ordered_json::array();
  for (std::size_t k = 0; k < photos.used.size(); ++k) {
    const auto& p = photos.used[k];
    ordered_json o = {{"file", p.file}, {"x", p.pose.position.x()}, {"y", p.pose.position.y()}, {"z", p.pose.position.z()}};
    // The attitude traced (the photo's own where it states one, else as --heading/--gimbal-pitch resolve it).
    if (k < poses.size()) {
      const auto& r = poses[k];
      o["yaw_deg"] = r.attitude.yaw_deg, o["pitch_deg"] = r.attitude.pitch_deg, o["roll_deg"] = r.attitude.roll_deg;
      o["yaw_source"] = r.yaw_source, o["pitch_source"] = r.pitch_source, o["roll_source"] = r.roll_source;
    } else {
      const auto opt = [](const std::optional<double>& v) { return v ? ordered_json(*v) : ordered_json(); };
      o["yaw_deg"] = opt(p.pose.yaw_deg), o["pitch_deg"] = opt(p.pose.pitch_deg), o["roll_deg"] = opt(p.pose.roll_deg);
    }
    o["time"] = p.time.empty() ? ordered_json() : ordered_json(p.time);
    o["source"] = p.source;
    used.push_back(std::move(o));
  }
  ordered_json skipped = ordered_json::array();
  for (const auto& s : photos.skipped) skipped.push_back({{"file", s.file}, {"kind", s.kind}, {"why", s.why}});
  ordered_json counts = ordered_json::object();
  for (const auto& [kind, n] : photos.skip_counts) counts[kind] = n;
  return {{"source", photos.source},
          {"used", std::move(used)},
          {"skipped", std::move(skipped)},
          {"skipped_counts", std::move(counts)},
          {"camera", photos.intrinsics.description},
          {"notes", photos.notes}};
}

ordered_json flown_json(const coverage::FlownComparison& c, const site::LoadedPhotos& photos) {
  const auto file = [&](std::size_t k) { return k < photos.used.size() ? ordered_json(photos.used[k].file) : ordered_json(); };
  ordered_json missing = ordered_json::array();
  for (const std::size_t p : c.missing_photos) {
    const Vec3& q = p < c.planned_cameras.size() ? c.planned_cameras[p] : Vec3::Zero();
    missing.push_back({{"planned", p}, {"x", q.x()}, {"y", q.y()}, {"z", q.z()}});
  }
  ordered_json extra = ordered_json::array();
  for (const std::size_t f : c.extra_photos) extra.push_back(file(f));
  ordered_json offsets = ordered_json::array();
  for (const auto& m : c.matches)
    offsets.push_back({{"planned", m.planned},
                       {"file", file(m.photo)},
                       {"offset_m", m.offset_m},
                       {"horizontal_m", m.horizontal_m},
                       {"vertical_m", m.vertical_m},
                       {"yaw_deviation_deg", m.yaw_deviation_deg},
                       {"pitch_deviation_deg", m.pitch_deviation_deg}});
  std::size_t lost_samples = 0;
  for (const auto l : c.lost) lost_samples += l;
  return {{"match_distance_m", c.match_distance_m}, {"planned_cameras", c.planned_cameras.size()},
          {"photos", photos.used.size()},           {"coverage_planned", c.coverage_planned},
          {"coverage_flown", c.coverage_flown},     {"lost_area_m2", c.lost_area_m2},
          {"lost_samples", lost_samples},           {"gained_area_m2", c.gained_area_m2},
          {"missing_photos", std::move(missing)},   {"extra_photos", std::move(extra)},
          {"offsets", std::move(offsets)}};
}

}  // namespace vantage::report::detail
