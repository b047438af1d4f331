#include "vantage/scene/leg_clearance.hpp"

#include <algorithm>
#include <cmath>

#include "vantage/core/parallel.hpp"

namespace vantage::scene {

namespace {
// Sampling every leg more finely than this would cost more than it finds: the clearance
// function is 1-Lipschitz along the leg, so between samples it can dip by at most step/2.
constexpr std::size_t kMaxSamplesPerLeg = 4000;
}  // namespace

std::vector<LegClearance> leg_clearances(const Scene& scene, const std::vector<Vec3>& wps, bool closed, double step_m,
                                         double radius) {
  std::vector<LegClearance> legs;
  if (wps.size() < 2) return legs;
  const std::size_t n = closed ? wps.size() : wps.size() - 1;
  legs.resize(n);
  parallel_for(n, 1, [&](std::size_t b, std::size_t e) {
    for (std::size_t l = b; l < e; ++l) {
      LegClearance& leg = legs[l];
      leg.from = l;
      leg.to = (l + 1) % wps.size();
      const Vec3 a = wps[leg.from], c = wps[leg.to];
      leg.length_m = (c - a).norm();
      leg.intersects = leg.length_m > 0 && scene.occluded(a, c);
      const std::size_t pieces =
          std::clamp<std::size_t>(static_cast<std::size_t>(std::ceil(leg.length_m / step_m)), 1, kMaxSamplesPerLeg);
      double best = INFINITY, best_t = 0;
      // A point query costs in proportion to the surface inside its radius (over a DEM, the
      // cells). The clearance is 1-Lipschitz, so the previous sample's clearance plus the step,
      // and the height above the surface below, bound it: querying with that radius instead of
      // the full one gives the same distance at a fraction of the cost (with the cell culling
      // of Scene::clearance, 12 s -> 2.4 s for a 279-waypoint survey over Mt St Helens).
      const double piece_m = leg.length_m / static_cast<double>(pieces);
      double prev = radius;
      for (std::size_t k = 0; k <= pieces; ++k) {
        const double t = static_cast<double>(k) / pieces;
        const Vec3 p = a + t * (c - a);
        double r = std::min(radius, prev + piece_m + 1e-3);
        if (const auto top = scene.top_surface(p.x(), p.y()); top && top->position.z() <= p.z())
          r = std::min(r, p.z() - top->position.z() + 1e-3);
        double d = scene.clearance(p, r);
        if (d >= r && r < radius) d = scene.clearance(p, radius);  // bound missed (rounding): full query
        prev = d;
        if (d < best) best = d, best_t = t;
      }
      // Golden-section refinement inside the bracket of the best sample.
      double lo = std::max(0.0, best_t - 1.0 / pieces), hi = std::min(1.0, best_t + 1.0 / pieces);
      const double g = (std::sqrt(5.0) - 1.0) / 2.0;
      for (int it = 0; it < 30 && (hi - lo) * leg.length_m > 1e-3; ++it) {
        const double t1 = hi - g * (hi - lo), t2 = lo + g * (hi - lo);
        const double d1 = scene.clearance(a + t1 * (c - a), radius), d2 = scene.clearance(a + t2 * (c - a), radius);
        if (d1 < best) best = d1, best_t = t1;
        if (d2 < best) best = d2, best_t = t2;
        if (d1 < d2) hi = t2;
        else lo = t1;
      }
      leg.min_clearance_m = leg.intersects ? 0.0 : best;
      leg.capped = !leg.intersects && best >= radius;
      leg.at = a + best_t * (c - a);
      if (leg.intersects)
        if (const auto hit = scene.closest_hit(a, c - a, 1.0)) leg.at = hit->position;  // where it enters
    }
  });
  return legs;
}

}  // namespace vantage::scene
