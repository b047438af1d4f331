#include "vantage/optimize/baselines.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

#include "delaunay.hpp"
#include "vantage/core/error.hpp"
#include "vantage/optimize/plan_evaluation.hpp"

namespace vantage::optimize {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
// Coarse levels of the uniform search before bisection.
constexpr int kUniformLevels = 8;
// A wall between neighbouring raster cells: a step of at least a low storey (2 m) and steeper
// than 70° over one cell, so that terrain slopes and pitched roofs are not walls.
constexpr double kWallStepM = 2.0;
constexpr double kWallSlopeDeg = 70.0;

// Whole millimetres inside [lo, hi], so that a plan written at millimetre precision keeps the range.
double mm_within(double z, double lo, double hi) {
  const double a = std::ceil(lo * 1000.0 - 1e-6) / 1000.0, b = std::floor(hi * 1000.0 + 1e-6) / 1000.0;
  return std::clamp(std::round(z * 1000.0) / 1000.0, a, std::max(a, b));
}

// Coverage exactly as compute_metrics sums it (sample order, double), so that equal sample sets
// give bit-equal coverage.
double measured_coverage(const coverage::Target& t, const coverage::CoverageResult& r) {
  double covered = 0.0, total = 0.0;
  for (std::size_t s = 0; s < t.size(); ++s) {
    total += t.area_m2[s];
    if (r.count[s] > 0) covered += t.area_m2[s];
  }
  return total > 0.0 ? covered / total : 0.0;
}

struct DisjointSets {
  std::vector<int> parent;
  explicit DisjointSets(int n) : parent(n) { std::iota(parent.begin(), parent.end(), 0); }
  int find(int a) {
    while (parent[a] != a) a = parent[a] = parent[parent[a]];
    return a;
  }
  void unite(int a, int b) {
    a = find(a), b = find(b);
    if (a != b) parent[std::max(a, b)] = std::min(a, b);
  }
};

}  // namespace

UniformBaseline uniform_baseline(const coverage::VisibilityKernel& kernel, const AltitudeConstraints& con,
                                 double target_coverage, double tolerance_m) {
  const auto& p = con.params();
  const std::size_t n = con.size();
  double h_lo = p.zmin_m, h_hi = p.zmax_m;
  if (p.absolute) {
    h_lo = INFINITY, h_hi = -INFINITY;
    for (std::size_t i = 0; i < n; ++i) {
      h_lo = std::min(h_lo, p.zmin_m - con.surface_z(i));
      h_hi = std::max(h_hi, p.zmax_m - con.surface_z(i));
    }
  }
  auto plan = [&](double h) {
    std::vector<double> z(n);
    for (std::size_t i = 0; i < n; ++i) {
      double v = con.surface_z(i) + h;
      if (p.absolute) v = std::clamp(v, p.zmin_m, p.zmax_m);
      z[i] = mm_within(v, con.lo_z(i), con.hi_z(i));
    }
    return z;
  };
  UniformBaseline out;
  auto coverage_at = [&](double h) {
    ++out.evaluations;
    return measured_coverage(kernel.target(), kernel.accumulate(plan_positions(con, plan(h))));
  };
  const double goal = target_coverage - 1e-12;
  double prev_h = h_lo, best_h = h_lo, best_cov = -1.0, found_h = NAN, found_cov = 0.0;
  for (int k = 0; k < kUniformLevels; ++k) {
    const double h = h_lo + (h_hi - h_lo) * k / (kUniformLevels - 1);
    const double c = coverage_at(h);
    if (c > best_cov) best_cov = c, best_h = h;
    if (c >= goal) {
      found_h = h, found_cov = c;
      break;
    }
    prev_h = h;
  }
  if (std::isnan(found_h)) {
    out.height_m = best_h;
    out.coverage = best_cov;
    out.reached = false;
  } else {
    double lo = prev_h, hi = found_h;
    if (hi == h_lo) lo = hi;
    while (hi - lo > tolerance_m) {
      const double mid = 0.5 * (lo + hi);
      const double c = coverage_at(mid);
      if (c >= goal) {
        hi = mid, found_cov = c;
      } else {
        lo = mid;
      }
    }
    out.height_m = hi;
    out.coverage = found_cov;
    out.reached = true;
  }
  out.z = plan(out.height_m);
  return out;
}

PaperRuleBaseline paper_rule_baseline(const coverage::Target& t, const AltitudeConstraints& con,
                                      const camera::ConeCamera& cone) {
  if (!t.is_raster()) throw_usage_error("the paper_rule baseline needs a raster target");
  const auto& p = con.params();
  const std::size_t n = con.size();
  const double tan_half = cone.tan_half();
  const int nx = t.nx, ny = t.ny;
  const double r = t.resolution_m;
  const int cells = nx * ny;

  // Raster heights and wall-bounded regions.
  std::vector<double> h(cells, kNaN);
  for (int c = 0; c < cells; ++c)
    if (t.cell_sample[c] >= 0) h[c] = t.z[t.cell_sample[c]];
  const double wall = std::max(kWallStepM, r * std::tan(kWallSlopeDeg * M_PI / 180.0));
  DisjointSets ds(cells);
  std::vector<char> rim(cells, 0);
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      const int c = j * nx + i;
      if (std::isnan(h[c])) continue;
      const int nb[2] = {i + 1 < nx ? c + 1 : -1, j + 1 < ny ? c + nx : -1};
      for (int d : nb) {
        if (d < 0 || std::isnan(h[d])) continue;
        const double dz = h[c] - h[d];
        if (std::abs(dz) <= wall) {
          ds.unite(c, d);
        } else {
          rim[dz > 0 ? c : d] = 1;  // the upper side of a wall
        }
      }
    }
  std::vector<int> size(cells, 0);
  for (int c = 0; c < cells; ++c)
    if (!std::isnan(h[c])) ++size[ds.find(c)];
  int ground = -1;
  for (int c = 0; c < cells; ++c)
    if (size[c] > 0 && (ground < 0 || size[c] > size[ground])) ground = c;
  std::vector<char> obstacle(cells, 0);  // by region root
  for (int c = 0; c < cells; ++c)
    if (rim[c]) obstacle[ds.find(c)] = 1;
  if (ground >= 0) obstacle[ground] = 0;
  // Per obstacle region: its top and its cells (for d_e).
  std::vector<int> region_index(cells, -1);
  std::vector<double> top;
  std::vector<std::vector<int>> members;
  for (int c = 0; c < cells; ++c) {
    if (std::isnan(h[c])) continue;
    const int root = ds.find(c);
    if (!obstacle[root]) continue;
    if (region_index[root] < 0) {
      region_index[root] = static_cast<int>(top.size());
      top.push_back(-INFINITY);
      members.emplace_back();
    }
    const int k = region_index[root];
    top[k] = std::max(top[k], h[c]);
    members[k].push_back(c);
  }

  std::vector<Vec2> xy(n);
  for (std::size_t i = 0; i < n; ++i) xy[i] = con.xy(i);
  const auto d_l = detail::longest_incident_delaunay_edge(xy);
  // Cell corners are the polygon vertices of a raster region: half a diagonal past the centre.
  const double corner = r * M_SQRT1_2;

  PaperRuleBaseline out;
  out.z.resize(n);
  out.waypoints.resize(n);
  for (std::size_t w = 0; w < n; ++w) {
    PaperRuleWaypoint& info = out.waypoints[w];
    const Vec2 q = xy[w];
    info.d_l_m = d_l[w];
    info.b_m = kNaN;
    // Cells whose centre lies within d_l (at least the cell under the waypoint).
    const double rad = std::max(d_l[w], 0.5 * r);
    const int i0 = std::max(0, static_cast<int>(std::floor((q.x() - rad - t.x0) / r)));
    const int i1 = std::min(nx - 1, static_cast<int>(std::floor((q.x() + rad - t.x0) / r)));
    const int j0 = std::max(0, static_cast<int>(std::floor((q.y() - rad - t.y0) / r)));
    const int j1 = std::min(ny - 1, static_cast<int>(std::floor((q.y() + rad - t.y0) / r)));
    double c_even = -INFINITY;
    std::vector<int> near;
    for (int j = j0; j <= j1; ++j)
      for (int i = i0; i <= i1; ++i) {
        const int c = j * nx + i;
        if (std::isnan(h[c])) continue;
        if ((t.cell_centre(i, j) - q).norm() > rad) continue;
        const int root = ds.find(c);
        if (obstacle[root]) {
          near.push_back(region_index[root]);
        } else {
          c_even = std::max(c_even, h[c]);
        }
      }
    std::sort(near.begin(), near.end());
    near.erase(std::unique(near.begin(), near.end()), near.end());
    if (!std::isfinite(c_even)) c_even = con.surface_z(w);
    info.c_m = c_even;
    int under = -1;
    {
      const int i = static_cast<int>(std::floor((q.x() - t.x0) / r)), j = static_cast<int>(std::floor((q.y() - t.y0) / r));
      if (i >= 0 && j >= 0 && i < nx && j < ny) {
        const int c = j * nx + i;
        if (!std::isnan(h[c]) && obstacle[ds.find(c)]) under = region_index[ds.find(c)];
      }
    }
    // Line 11 over the even area, lines 13/15 for each obstacle within d_l.
    double z = std::max(con.lo_z(w), c_even + d_l[w] / tan_half);
    info.line = 11;
    for (int k : near) {
      double d_e = 0.0;
      for (int c : members[k]) d_e = std::max(d_e, (t.cell_centre(c % nx, c / nx) - q).norm() + corner);
      const double d_hat = std::max(d_e, d_l[w]);
      const double zk = top[k] + p.clearance_m + d_hat / tan_half;
      if (std::isnan(info.b_m) || top[k] > info.b_m) info.b_m = top[k];
      if (zk > z) {
        z = zk;
        info.line = k == under ? 15 : 13;
        info.d_hat_m = d_hat;
      }
    }
    if (z > con.hi_z(w)) {
      z = con.hi_z(w);
      info.capped = true;
    }
    out.z[w] = mm_within(z, con.lo_z(w), con.hi_z(w));
  }
  return out;
}

}  // namespace vantage::optimize
