#include "vantage/plan/candidates.hpp"

#include <algorithm>
#include <cmath>

#include "vantage/camera/cone.hpp"
#include "vantage/core/error.hpp"
#include "vantage/core/parallel.hpp"

namespace vantage::plan {

void CandidateParams::validate() const {
  for (double h : heights_m)
    if (!(h > 0.0) || !std::isfinite(h)) throw_usage_error("`heights` must be positive metres above the surface");
  if (!(min_height_m > 0.0) || !(max_height_m >= min_height_m) || !std::isfinite(max_height_m))
    throw_usage_error("`zmin` and `zmax` must satisfy 0 < zmin <= zmax");
  if (levels < 1) throw_usage_error("`levels` must be at least 1");
  camera::ConeCamera{fov_deg}.validate();
  if (!(spacing_factor > 0.0) || !std::isfinite(spacing_factor))
    throw_usage_error("`candidate_spacing` must be a positive factor of the footprint radius");
  if (!(clearance_m >= 0.0) || !std::isfinite(clearance_m)) throw_usage_error("`clearance_m` must be 0 or positive metres");
  if (max_candidates < 1) throw_usage_error("`max_candidates` must be at least 1");
}

std::vector<double> CandidateParams::resolved_heights() const {
  std::vector<double> h = heights_m;
  if (h.empty()) {
    for (int k = 1; k <= levels; ++k) {
      const double v = max_height_m * k / levels;
      if (v >= min_height_m - 1e-9) h.push_back(v);
    }
    if (h.empty()) h.push_back(min_height_m);
  }
  std::sort(h.begin(), h.end());
  h.erase(std::unique(h.begin(), h.end()), h.end());
  return h;
}

CandidateSet make_candidates(const scene::Scene& scene, const geometry::MultiPolygon& area, const CandidateParams& params) {
  params.validate();
  if (area.empty()) throw_usage_error("the area of interest is empty");
  auto heights = params.resolved_heights();
  const camera::ConeCamera cone{params.fov_deg};
  const double a = area.area();
  // Triangular lattice of spacing s: one point per (√3/2)·s².
  auto estimate = [&](const std::vector<double>& hs) {
    double e = 0.0;
    for (double h : hs) {
      const double s = params.spacing_factor * cone.footprint_radius(h);
      e += a / (0.8660254037844386 * s * s) + area.polygons.size();
    }
    return e;
  };
  CandidateSet out;
  const double budget = static_cast<double>(params.max_candidates);
  // Over budget: leave out the low levels first. Spreading every level instead opens gaps
  // between the high footprints, and then no choice covers the area (measured on Mt St Helens at
  // 120 m: 82 % reachable when spread, 95 % reached with the low levels left out).
  while (heights.size() > 1 && estimate(heights) > budget) {
    out.dropped_heights_m.push_back(heights.front());
    heights.erase(heights.begin());
  }
  if (estimate(heights) > budget) out.spacing_scale = std::sqrt(estimate(heights) / budget);
  const auto [lo, hi] = area.bounds();

  std::vector<double> xs, ys, hs;
  for (double h : heights) {
    const double s = params.spacing_factor * cone.footprint_radius(h) * out.spacing_scale;
    const double row = 0.8660254037844386 * s;
    // Rows start half a spacing in, so that a small area still gets a point in its middle.
    const double oy = lo.y() + 0.5 * std::fmod(hi.y() - lo.y(), row);
    for (long j = 0; oy + j * row <= hi.y(); ++j) {
      const double y = oy + j * row;
      const double ox = lo.x() + 0.5 * std::fmod(hi.x() - lo.x(), s) + ((j & 1) ? 0.5 * s : 0.0);
      for (double x = ox; x <= hi.x(); x += s)
        if (area.contains(Vec2(x, y))) xs.push_back(x), ys.push_back(y), hs.push_back(h);
    }
  }
  const std::size_t n = xs.size();
  std::vector<double> z(n);
  std::vector<float> nx(n), ny(n), nz(n);
  scene.top_surface_many(n, xs.data(), ys.data(), z.data(), nx.data(), ny.data(), nz.data());
  std::vector<char> keep(n, 0);
  parallel_for(n, 256, [&](std::size_t b, std::size_t e) {
    for (std::size_t k = b; k < e; ++k) {
      if (std::isnan(z[k])) continue;
      const Vec3 p(xs[k], ys[k], z[k] + hs[k]);
      keep[k] = params.clearance_m <= 0.0 || scene.clearance(p, params.clearance_m) >= params.clearance_m ? 1 : 2;
    }
  });
  for (std::size_t k = 0; k < n; ++k) {
    if (keep[k] == 0) {
      ++out.rejected_no_surface;
    } else if (keep[k] == 2) {
      ++out.rejected_clearance;
    } else {
      out.positions.emplace_back(xs[k], ys[k], z[k] + hs[k]);
      out.height_m.push_back(hs[k]);
    }
  }
  return out;
}

}  // namespace vantage::plan
