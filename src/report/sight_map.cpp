#include "report/sight_map.hpp"

#include <fmt/format.h>

#include <algorithm>

namespace vantage::report::detail {

namespace {

bool lost_at(const std::vector<coverage::Stretch>& lost, double s) {
  return std::any_of(lost.begin(), lost.end(), [&](const coverage::Stretch& r) { return s > r.first && s < r.second; });
}

// Appends the point to the current piece, starting a new one when the state changes.
void extend(std::vector<MapSightPiece>& out, bool& open, const Vec2& p, bool lost) {
  if (open && out.back().lost == lost) {
    if (out.back().b != out.back().a) out.back().via.push_back(out.back().b);
    out.back().b = p;
    return;
  }
  const Vec2 start = open ? out.back().b : p;
  out.push_back({start, p, lost, {}});
  open = true;
}

}  // namespace

void add_path_sight(HeatmapInput& hm, const std::vector<coverage::FlownPath>& paths, const coverage::LineOfSight* los,
                    const coverage::ReturnToHome* rth) {
  if (los && !los->pilots.empty()) {
    std::size_t offset = 0;
    for (const auto& path : paths) {
      std::vector<double> along(path.leg_ends.size(), 0.0);  // metres flown into each leg so far
      bool open = false;
      for (std::size_t k = 0; k + 1 < path.points.size() && k < path.segment_leg.size(); ++k) {
        const std::size_t leg = offset + path.segment_leg[k];
        if (leg >= los->legs.size()) break;
        const auto& lost = los->legs[leg].lost;
        const Vec3 &a = path.points[k], &b = path.points[k + 1];
        const double L = (b - a).norm(), s0 = along[path.segment_leg[k]], s1 = s0 + L;
        // The segment's cuts: its ends and every stretch boundary inside it.
        std::vector<double> cuts = {s0};
        for (const auto& [lo, hi] : lost)
          for (double c : {lo, hi})
            if (c > s0 && c < s1) cuts.push_back(c);
        cuts.push_back(s1);
        std::sort(cuts.begin(), cuts.end());
        auto at = [&](double s) { return Vec2((L > 0 ? a + (b - a) * ((s - s0) / L) : a).head<2>()); };
        if (!open) extend(hm.sight, open, at(s0), lost_at(lost, 0.5 * (cuts[0] + cuts[1])));
        for (std::size_t c = 0; c + 1 < cuts.size(); ++c)
          extend(hm.sight, open, at(cuts[c + 1]), lost_at(lost, 0.5 * (cuts[c] + cuts[c + 1])));
        along[path.segment_leg[k]] = s1;
      }
      offset += path.leg_ends.size();
    }
  }
  add_sight_markers(hm, los, rth);
}

void add_sight_markers(HeatmapInput& hm, const coverage::LineOfSight* los, const coverage::ReturnToHome* rth) {
  if (los) {
    for (const auto& o : los->pilots) hm.observers.push_back({o.position.head<2>(), o.label});
    // An antenna is drawn once when it is not also a pilot's transmitter.
    for (const auto& o : los->radios)
      if (std::none_of(los->pilots.begin(), los->pilots.end(),
                       [&](const coverage::Observer& p) { return p.position == o.position; }))
        hm.observers.push_back({o.position.head<2>(), o.label});
  }
  if (rth && rth->unsafe_samples > 0)
    hm.warnings.push_back({rth->worst.at.head<2>(), fmt::format("RTH needs {:.0f} m", rth->worst.safe_rth_altitude_m)});
}

}  // namespace vantage::report::detail
