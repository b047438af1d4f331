#include "vantage/coverage/path_sight.hpp"

#include <fmt/format.h>

#include <algorithm>

#include "vantage/core/error.hpp"

namespace vantage::coverage {

namespace {

// Appends `s` shifted by `offset` metres, joining a stretch that touches the last one (a loss
// across a segment joint is one stretch of the leg).
void append_stretches(std::vector<Stretch>& out, const std::vector<Stretch>& s, double offset) {
  for (const auto& [a, b] : s) {
    if (!out.empty() && a + offset <= out.back().second + 1e-6) out.back().second = std::max(out.back().second, b + offset);
    else out.emplace_back(a + offset, b + offset);
  }
}

// Adds segment `s` to leg `leg` (shares as lengths until finish_leg).
void add_segment(LegSight& leg, const LegSight& s) {
  const double offset = leg.length_m;
  leg.length_m += s.length_m;
  leg.samples += s.samples;
  leg.los_lost_m += s.los_lost_m;
  append_stretches(leg.lost, s.lost, offset);
  leg.los_certified_share += s.los_certified_share * s.length_m;
  leg.max_distance_m = std::max(leg.max_distance_m, s.max_distance_m);
  leg.beyond_vlos_m += s.beyond_vlos_m;
  append_stretches(leg.beyond_vlos, s.beyond_vlos, offset);
  leg.fresnel_share += s.fresnel_share * s.length_m;
  append_stretches(leg.fresnel_blocked, s.fresnel_blocked, offset);
}

void finish_leg(LegSight& leg) {
  if (leg.length_m > 0) {
    leg.los_share = 1.0 - leg.los_lost_m / leg.length_m;
    leg.los_certified_share /= leg.length_m;
    leg.fresnel_share /= leg.length_m;
  } else {
    leg.los_share = leg.fresnel_share = 1.0;
    leg.los_certified_share = 0.0;
  }
}

double path_length(const FlownPath& p) {
  double L = 0.0;
  for (std::size_t k = 0; k + 1 < p.points.size(); ++k) L += (p.points[k + 1] - p.points[k]).norm();
  return L;
}

}  // namespace

void FlownPath::validate() const {
  const std::size_t segments = points.size() < 2 ? 0 : points.size() - 1;
  if (segment_leg.size() != segments)
    throw Error(ErrorCategory::kInternal,
                fmt::format("flown path: {} segment legs for {} segments", segment_leg.size(), segments));
  for (std::size_t k = 0; k < segment_leg.size(); ++k)
    if (segment_leg[k] >= leg_ends.size() || (k > 0 && segment_leg[k] < segment_leg[k - 1]))
      throw Error(ErrorCategory::kInternal, fmt::format("flown path: segment {} has leg {} of {} (legs must not decrease)", k,
                                                        segment_leg[k], leg_ends.size()));
}

LineOfSight line_of_sight_along(const scene::Scene& scene, const std::vector<FlownPath>& paths,
                                const std::vector<Observer>& pilots, const std::vector<Observer>& radios,
                                const LineOfSightSettings& settings) {
  LineOfSight out;
  out.pilots = pilots, out.radios = radios, out.settings = settings;
  for (const FlownPath& path : paths) {
    path.validate();
    const LineOfSight seg = line_of_sight(scene, path.points, false, pilots, radios, settings);
    std::vector<LegSight> legs(path.leg_ends.size());
    for (std::size_t l = 0; l < legs.size(); ++l) legs[l].from = path.leg_ends[l].first, legs[l].to = path.leg_ends[l].second;
    for (auto& l : legs) l.los_share = l.fresnel_share = 0.0;  // sums until finish_leg
    for (std::size_t k = 0; k < seg.legs.size(); ++k) add_segment(legs[path.segment_leg[k]], seg.legs[k]);
    for (auto& l : legs) {
      finish_leg(l);
      out.legs.push_back(std::move(l));
    }
    out.rays += seg.rays, out.distance_queries += seg.distance_queries, out.seconds += seg.seconds;
  }
  sum_legs(out);
  return out;
}

ReturnToHome return_to_home_along(const scene::Scene& scene, const std::vector<FlownPath>& paths, const Vec3& home,
                                  const RthSettings& settings, const Target* heights) {
  ReturnToHome out;
  out.home = home;
  out.settings = settings;
  double total = 0.0, unsafe_len = 0.0;
  bool have_worst = false;
  std::size_t leg_offset = 0;
  for (const FlownPath& path : paths) {
    path.validate();
    ReturnToHome r = return_to_home(scene, path.points, false, home, settings, heights);
    auto relabel = [&](RthSample& s) {
      s.leg = leg_offset + (path.segment_leg.empty() ? 0 : path.segment_leg[std::min(s.leg, path.segment_leg.size() - 1)]);
    };
    relabel(r.worst);
    for (auto& s : r.unsafe) relabel(s);
    const double L = path_length(path);
    total += L, unsafe_len += r.unsafe_share * L;
    out.cell_m = std::max(out.cell_m, r.cell_m);
    out.samples += r.samples, out.unsafe_samples += r.unsafe_samples;
    // As within one route: the highest needed altitude, an unsafe sample before a safe one at it.
    if (!have_worst || r.worst.safe_rth_altitude_m > out.worst.safe_rth_altitude_m ||
        (r.worst.unsafe && !out.worst.unsafe && r.worst.safe_rth_altitude_m >= out.worst.safe_rth_altitude_m)) {
      out.worst = r.worst;
      have_worst = true;
    }
    out.min_safe_rth_altitude_m = std::max(out.min_safe_rth_altitude_m, r.min_safe_rth_altitude_m);
    for (const auto& s : r.unsafe)
      if (out.unsafe.size() < ReturnToHome::kMaxListed) out.unsafe.push_back(s);
    out.seconds += r.seconds, out.raster_seconds += r.raster_seconds;
    leg_offset += path.leg_ends.size();
  }
  out.unsafe_share = total > 0 ? unsafe_len / total : (out.unsafe_samples > 0 ? 1.0 : 0.0);
  return out;
}

}  // namespace vantage::coverage
