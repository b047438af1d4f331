#include "vantage/optimize/baselines.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

#include "delaunay.hpp"
#include "vantage/core/error.hpp"
#include "vantage/optimize/paper_rule.hpp"
#include "vantage/optimize/plan_evaluation.hpp"

namespace vantage::optimize {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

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

// The raster as regions bounded by walls (the paper's obstacles G_i are not given: they are
// found). Cells joined across every step that is no wall form regions; the largest is the ground;
// any other region on the upper side of a wall is an obstacle with its top b and its cells.
struct WallRegions {
  std::vector<double> h;  // per cell: surface z, NaN without a sample
  DisjointSets ds{0};
  std::vector<char> obstacle;             // per region root
  std::vector<int> region_index;          // per region root: index into top / members, -1 when no obstacle
  std::vector<double> top;                // per obstacle: b
  std::vector<std::vector<int>> members;  // per obstacle: its cells

  // Obstacle index of cell c, -1 when c is ground or has no sample.
  int obstacle_of(int c) {
    if (std::isnan(h[c])) return -1;
    const int root = ds.find(c);
    return obstacle[root] ? region_index[root] : -1;
  }
};

// A wall between neighbouring raster cells: a step of at least a low storey (2 m) and steeper
// than 70° over one cell, so that terrain slopes and pitched roofs are not walls.
constexpr double kWallStepM = 2.0;
constexpr double kWallSlopeDeg = 70.0;

// Joins neighbouring cells across steps that are no wall; returns the upper side of each wall.
std::vector<char> join_across_non_walls(const coverage::Target& t, WallRegions& g) {
  const int nx = t.nx, ny = t.ny;
  const double wall = std::max(kWallStepM, t.resolution_m * std::tan(kWallSlopeDeg * M_PI / 180.0));
  std::vector<char> rim(g.h.size(), 0);
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      const int c = j * nx + i;
      if (std::isnan(g.h[c])) continue;
      const int nb[2] = {i + 1 < nx ? c + 1 : -1, j + 1 < ny ? c + nx : -1};
      for (int d : nb) {
        if (d < 0 || std::isnan(g.h[d])) continue;
        const double dz = g.h[c] - g.h[d];
        if (std::abs(dz) <= wall) {
          g.ds.unite(c, d);
        } else {
          rim[dz > 0 ? c : d] = 1;
        }
      }
    }
  return rim;
}

WallRegions wall_regions(const coverage::Target& t) {
  const int cells = t.nx * t.ny;
  WallRegions g;
  g.h.assign(cells, kNaN);
  for (int c = 0; c < cells; ++c)
    if (t.cell_sample[c] >= 0) g.h[c] = t.z[t.cell_sample[c]];
  g.ds = DisjointSets(cells);
  const std::vector<char> rim = join_across_non_walls(t, g);
  std::vector<int> size(cells, 0);
  for (int c = 0; c < cells; ++c)
    if (!std::isnan(g.h[c])) ++size[g.ds.find(c)];
  int ground = -1;
  for (int c = 0; c < cells; ++c)
    if (size[c] > 0 && (ground < 0 || size[c] > size[ground])) ground = c;
  g.obstacle.assign(cells, 0);
  for (int c = 0; c < cells; ++c)
    if (rim[c]) g.obstacle[g.ds.find(c)] = 1;
  if (ground >= 0) g.obstacle[ground] = 0;
  g.region_index.assign(cells, -1);
  for (int c = 0; c < cells; ++c) {
    if (std::isnan(g.h[c])) continue;
    const int root = g.ds.find(c);
    if (!g.obstacle[root]) continue;
    if (g.region_index[root] < 0) {
      g.region_index[root] = static_cast<int>(g.top.size());
      g.top.push_back(-INFINITY);
      g.members.emplace_back();
    }
    const int k = g.region_index[root];
    g.top[k] = std::max(g.top[k], g.h[c]);
    g.members[k].push_back(c);
  }
  return g;
}

// What lies within `rad` of q (cells by their centre, at least the cell under q): the highest
// even (non-obstacle) surface (-inf when there is none) and the obstacles, ascending.
struct Neighbourhood {
  double c_even = -INFINITY;
  std::vector<int> obstacles;
};

Neighbourhood neighbourhood(const coverage::Target& t, WallRegions& g, const Vec2& q, double rad) {
  const double r = t.resolution_m;
  const int i0 = std::max(0, static_cast<int>(std::floor((q.x() - rad - t.x0) / r)));
  const int i1 = std::min(t.nx - 1, static_cast<int>(std::floor((q.x() + rad - t.x0) / r)));
  const int j0 = std::max(0, static_cast<int>(std::floor((q.y() - rad - t.y0) / r)));
  const int j1 = std::min(t.ny - 1, static_cast<int>(std::floor((q.y() + rad - t.y0) / r)));
  Neighbourhood nb;
  for (int j = j0; j <= j1; ++j)
    for (int i = i0; i <= i1; ++i) {
      const int c = j * t.nx + i;
      if (std::isnan(g.h[c])) continue;
      if ((t.cell_centre(i, j) - q).norm() > rad) continue;
      const int k = g.obstacle_of(c);
      if (k >= 0) {
        nb.obstacles.push_back(k);
      } else {
        nb.c_even = std::max(nb.c_even, g.h[c]);
      }
    }
  std::sort(nb.obstacles.begin(), nb.obstacles.end());
  nb.obstacles.erase(std::unique(nb.obstacles.begin(), nb.obstacles.end()), nb.obstacles.end());
  return nb;
}

// The obstacle under q, -1 when q is over the ground or outside the raster.
int obstacle_under(const coverage::Target& t, WallRegions& g, const Vec2& q) {
  const int i = static_cast<int>(std::floor((q.x() - t.x0) / t.resolution_m));
  const int j = static_cast<int>(std::floor((q.y() - t.y0) / t.resolution_m));
  if (i < 0 || j < 0 || i >= t.nx || j >= t.ny) return -1;
  return g.obstacle_of(j * t.nx + i);
}

// Lines 11–15 for waypoint w at q with its d_l: returns z (not yet capped) and fills `info`.
double paper_rule_z(const coverage::Target& t, WallRegions& g, const AltitudeConstraints& con, const camera::ConeCamera& cone,
                    std::size_t w, const Vec2& q, double d_l, PaperRuleWaypoint& info) {
  // Cell corners are the polygon vertices of a raster region: half a diagonal past the centre.
  const double corner = t.resolution_m * M_SQRT1_2;
  info.d_l_m = d_l;
  info.b_m = kNaN;
  Neighbourhood nb = neighbourhood(t, g, q, std::max(d_l, 0.5 * t.resolution_m));
  if (!std::isfinite(nb.c_even)) nb.c_even = con.surface_z(w);
  info.c_m = nb.c_even;
  PaperRuleInputs in;
  in.d_l_m = d_l;
  in.ground_z_m = nb.c_even;
  in.relief_c_m = con.params().relief_c_m;
  in.zmin_z_m = con.lo_z(w);
  in.c2_m = con.params().clearance_m;
  const int under = obstacle_under(t, g, q);
  for (int k : nb.obstacles) {
    double d_e = 0.0;
    for (int c : g.members[k]) d_e = std::max(d_e, (t.cell_centre(c % t.nx, c / t.nx) - q).norm() + corner);
    in.obstacles.push_back({g.top[k], d_e, k == under});
    if (std::isnan(info.b_m) || g.top[k] > info.b_m) info.b_m = g.top[k];
  }
  const PaperRuleAltitude a = paper_rule_altitude(in, cone);
  info.line = a.line;
  info.d_hat_m = a.d_hat_m;
  return a.z_m;
}

// Coarse levels of the uniform search before bisection, and of the objective search above it.
constexpr int kUniformLevels = 8;
// Golden-section steps of the uniform objective search: the bracket shrinks to 0.618^8 ≈ 2 %
// of a level's spacing.
constexpr int kUniformGoldenSteps = 8;

// From the lowest height that keeps the target up to h_hi: the common height with the least
// objective among those keeping the target (levels, then golden section around the best).
template <class Plan>
void search_uniform_objective(const coverage::VisibilityKernel& kernel, const AltitudeConstraints& con, const Plan& plan,
                              double goal, double h_hi, Objective objective, UniformBaseline& out) {
  auto value_at = [&](double h) {
    ++out.evaluations;
    const PlanEvaluation e = evaluate_plan(kernel, con, plan(h));
    return e.coverage >= goal ? objective_value(e, objective) : INFINITY;
  };
  const double h0 = out.height_m;
  std::vector<double> hs, vs;
  for (int k = 0; k < kUniformLevels; ++k) {
    hs.push_back(h0 + (h_hi - h0) * k / (kUniformLevels - 1));
    vs.push_back(value_at(hs.back()));
  }
  const auto kb = static_cast<std::size_t>(std::min_element(vs.begin(), vs.end()) - vs.begin());
  double best_h = hs[kb], best_v = vs[kb];
  double a = hs[kb == 0 ? 0 : kb - 1], b = hs[std::min(kb + 1, hs.size() - 1)];
  const double g = 0.5 * (std::sqrt(5.0) - 1.0);
  double x1 = b - g * (b - a), x2 = a + g * (b - a), f1 = value_at(x1), f2 = value_at(x2);
  for (int k = 0; k < kUniformGoldenSteps && b - a > 1e-3; ++k) {
    if (f1 <= f2) {
      b = x2, x2 = x1, f2 = f1, x1 = b - g * (b - a), f1 = value_at(x1);
    } else {
      a = x1, x1 = x2, f1 = f2, x2 = a + g * (b - a), f2 = value_at(x2);
    }
    if (f1 < best_v) best_v = f1, best_h = x1;
    if (f2 < best_v) best_v = f2, best_h = x2;
  }
  if (!std::isfinite(best_v)) return;
  out.height_m = best_h;
  ++out.evaluations;
  out.coverage = evaluate_plan(kernel, con, plan(best_h)).coverage;
}

}  // namespace

UniformBaseline uniform_baseline(const coverage::VisibilityKernel& kernel, const AltitudeConstraints& con, double target_coverage,
                                 Objective objective, double tolerance_m) {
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
  out.lowest_height_m = out.height_m;
  if (out.reached && objective != Objective::kHeightMean) search_uniform_objective(kernel, con, plan, goal, h_hi, objective, out);
  out.z = plan(out.height_m);
  out.objective = objective_value(evaluate_plan(kernel, con, out.z), objective);
  return out;
}

PaperRuleBaseline paper_rule_baseline(const coverage::Target& t, const AltitudeConstraints& con, const camera::ConeCamera& cone) {
  if (!t.is_raster()) throw_usage_error("the paper_rule baseline needs a raster target");
  const std::size_t n = con.size();
  WallRegions regions = wall_regions(t);
  std::vector<Vec2> xy(n);
  for (std::size_t i = 0; i < n; ++i) xy[i] = con.xy(i);
  const auto d_l = detail::longest_incident_delaunay_edge(xy);

  PaperRuleBaseline out;
  out.z.resize(n);
  out.waypoints.resize(n);
  for (std::size_t w = 0; w < n; ++w) {
    PaperRuleWaypoint& info = out.waypoints[w];
    double z = paper_rule_z(t, regions, con, cone, w, xy[w], d_l[w], info);
    if (z > con.hi_z(w)) {
      z = con.hi_z(w);
      info.capped = true;
    }
    out.z[w] = mm_within(z, con.lo_z(w), con.hi_z(w));
  }
  return out;
}

}  // namespace vantage::optimize
