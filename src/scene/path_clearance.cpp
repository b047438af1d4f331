#include "vantage/scene/path_clearance.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

namespace vantage::scene {

namespace {

constexpr double kFinestM = 1e-3;  // intervals shorter than this (in path length) are not split
constexpr std::size_t kMaxQueries = 200'000;

struct Sample {
  double u, d;
};

}  // namespace

PathClearance path_clearance(const Scene& scene, const std::function<Vec3(double)>& point, double speed_bound, double required,
                             double radius) {
  PathClearance out;
  const double K = std::max(speed_bound, 1e-9);
  auto distance = [&](double u) {
    ++out.queries;
    return scene.clearance(point(u), radius);
  };
  // Initial spacing: a sample every max(required / 2, 0.5 m) of path bound, at least 8 a path.
  const double spacing = std::max(0.5 * required, 0.5);
  const std::size_t n = std::clamp<std::size_t>(std::size_t(std::ceil(K / spacing)), 8, 100'000);
  std::vector<Sample> samples(n + 1);
  for (std::size_t k = 0; k <= n; ++k) samples[k] = {double(k) / double(n), distance(double(k) / double(n))};
  out.min_clearance_m = INFINITY;
  out.certified_m = INFINITY;
  auto note = [&](const Sample& s) {
    if (s.d < out.min_clearance_m) out.min_clearance_m = s.d, out.at_u = s.u;
  };
  for (const Sample& s : samples) note(s);
  // Each interval: certified when its bound clears the requirement (or it is already violated at
  // an end, then the bound is only recorded); else split.
  for (std::size_t k = 0; k < n; ++k) {
    std::vector<std::pair<Sample, Sample>> work{{samples[k], samples[k + 1]}};
    while (!work.empty()) {
      const auto [a, b] = work.back();
      work.pop_back();
      const double span = K * (b.u - a.u);
      const double bound = 0.5 * (a.d + b.d - span);
      const bool settled =
          bound >= required || a.d < required || b.d < required || span <= kFinestM || out.queries >= kMaxQueries;
      if (settled) {
        out.certified_m = std::min(out.certified_m, std::max(0.0, std::min({bound, a.d, b.d})));
        continue;
      }
      const Sample m{0.5 * (a.u + b.u), distance(0.5 * (a.u + b.u))};
      note(m);
      work.push_back({m, b});
      work.push_back({a, m});
    }
  }
  out.at = point(out.at_u);
  out.violated = out.min_clearance_m < required;
  // A distance query cannot tell inside from outside: a path through a building is only "close"
  // to its walls. Where the samples are too close, the chords between them are traced.
  if (out.violated)
    for (std::size_t k = 0; k < n && !out.intersects; ++k) {
      if (samples[k].d >= required && samples[k + 1].d >= required) continue;
      const Vec3 a = point(samples[k].u), b = point(samples[k + 1].u);
      if (const auto hit = scene.closest_hit(a, b - a, 1.0)) {
        out.intersects = true;
        out.min_clearance_m = out.certified_m = 0.0;
        out.at = hit->position;
        out.at_u = samples[k].u + (samples[k + 1].u - samples[k].u) * hit->distance / std::max((b - a).norm(), 1e-12);
      }
    }
  return out;
}

}  // namespace vantage::scene
