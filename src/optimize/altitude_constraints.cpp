#include "vantage/optimize/altitude_constraints.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numeric>

#include "vantage/core/error.hpp"

namespace vantage::optimize {

namespace {

// Clearance is kept with a 1 cm margin: Embree answers in float (≈ 2 mm at 20 km from the scene
// origin) and plans are written with millimetre precision.
constexpr double kClearanceMarginM = 0.01;
// Separation is exact in double; 1 mm covers the millimetre rounding of the output.
constexpr double kSeparationMarginM = 0.001;
// Smallest step of the clearance walk along z. Where the clearance is flat in z (beside a wall at
// about c2) each query proves only a sliver; the unproven gaps of at most this size count as
// infeasible, so the walk is conservative.
constexpr double kMinClearanceStepM = 0.05;
// Point queries search this far beyond c2: farther surfaces only let the walk take longer steps,
// while the query cost grows with the radius.
constexpr double kClearanceProbeM = 20.0;

double ceil_mm(double z) { return std::ceil(z * 1000.0 - 1e-6) / 1000.0; }
double floor_mm(double z) { return std::floor(z * 1000.0 + 1e-6) / 1000.0; }

// Appends [lo, hi] to a sorted list, merging with the last interval when they touch.
void push_interval(std::vector<ZInterval>& v, double lo, double hi) {
  if (lo > hi) return;
  if (!v.empty() && lo <= v.back().hi) {
    v.back().hi = std::max(v.back().hi, hi);
    return;
  }
  v.push_back({lo, hi});
}

std::vector<ZInterval> clearance_walk(const scene::Scene& scene, const Vec2& xy, double lo, double hi, double c2) {
  std::vector<ZInterval> out;
  if (c2 <= 0.0) {
    out.push_back({lo, hi});
    return out;
  }
  const double need = c2 + kClearanceMarginM;
  const double radius = need + kClearanceProbeM;
  // Above the scene's top by `need` every z is clear: no walk of probe-sized steps up to a --zmax
  // of 1e12 m (10^11 clearance queries).
  const double free_above = scene.bounds().max.z() + need;
  double z = lo;
  while (true) {
    if (z >= free_above) {
      push_interval(out, z, hi);
      break;
    }
    const double q = scene.clearance(Vec3(xy.x(), xy.y(), z), radius);
    double step;
    if (q >= need) {
      // 1-Lipschitz: clearance(z ± t) ≥ q − t ≥ need for t ≤ q − need.
      const double d = q - need;
      push_interval(out, std::max(lo, z - d), std::min(hi, z + d));
      step = std::max(d, kMinClearanceStepM);
    } else {
      step = std::max(need - q, kMinClearanceStepM);
    }
    if (z >= hi) break;
    z = std::min(hi, z + step);
  }
  return out;
}

}  // namespace

std::string Violation::message() const {
  // Messages count waypoints from 1, as the heatmaps and ground stations do (JSON keeps indices).
  const std::string w = "waypoint " + std::to_string(waypoint + 1) + ": ";
  switch (kind) {
    case Kind::kBelowMin:
      return w + "altitude " + fmt::format("{:.3f}", value_m) + " m below --zmin " + fmt::format("{:g}", limit_m) + " m";
    case Kind::kAboveMax:
      return w + "altitude " + fmt::format("{:.3f}", value_m) + " m above --zmax " + fmt::format("{:g}", limit_m) + " m";
    case Kind::kClearance:
      return w + "clearance " + fmt::format("{:.3f}", value_m) + " m from the nearest surface < --clearance " +
             fmt::format("{:g}", limit_m) + " m";
    case Kind::kSeparation:
      return w + "distance " + fmt::format("{:.3f}", value_m) + " m to waypoint " + std::to_string(other.value_or(0) + 1) +
             " < --separation " + fmt::format("{:g}", limit_m) + " m";
  }
  return w;
}

AltitudeConstraints::AltitudeConstraints(const scene::Scene& scene, std::vector<Vec2> xy, const AltitudeParams& params)
    : scene_(&scene), params_(params), xy_(std::move(xy)) {
  params_.validate();
  const std::size_t n = xy_.size();
  if (n == 0) throw Error(ErrorCategory::kInput, "the plan has no waypoints");
  surface_z_.resize(n);
  lo_z_.resize(n);
  hi_z_.resize(n);
  feasible_.resize(n);
  const double scene_floor = scene.bounds().min.z();
  for (std::size_t i = 0; i < n; ++i) {
    const std::string name = "waypoint " + std::to_string(i + 1) + " (x " + fmt::format("{:.2f}", xy_[i].x()) + ", y " +
                             fmt::format("{:.2f}", xy_[i].y()) + ")";
    if (!std::isfinite(xy_[i].x()) || !std::isfinite(xy_[i].y()))
      throw Error(ErrorCategory::kInput, "waypoint " + std::to_string(i + 1) + " has a non-finite position");
    const auto top = scene.top_surface(xy_[i].x(), xy_[i].y());
    if (!top && !params_.absolute)
      throw Error(ErrorCategory::kInput, name +
                                             " has no surface under it, so `zmin`/`zmax` above the surface are undefined there "
                                             "(use `absolute` for local z)");
    surface_z_[i] = top ? top->position.z() : scene_floor;
    lo_z_[i] = params_.absolute ? params_.zmin_m : surface_z_[i] + params_.zmin_m;
    hi_z_[i] = params_.absolute ? params_.zmax_m : surface_z_[i] + params_.zmax_m;
    std::vector<ZInterval> mm;
    for (const auto& iv : clearance_walk(scene, xy_[i], lo_z_[i], hi_z_[i], params_.clearance_m))
      push_interval(mm, ceil_mm(iv.lo), floor_mm(iv.hi));
    if (mm.empty()) {
      if (params_.clearance_m > 0.0)
        throw Error(ErrorCategory::kInput, name + ": no altitude in z " + fmt::format("{:.2f}", lo_z_[i]) + ".." +
                                               fmt::format("{:.2f}", hi_z_[i]) + " keeps `clearance_m` " +
                                               fmt::format("{:g}", params_.clearance_m) + " m from every surface");
      throw Error(ErrorCategory::kInput, name + ": its altitude range z " + fmt::format("{:.4f}", lo_z_[i]) + ".." +
                                             fmt::format("{:.4f}", hi_z_[i]) + " holds no whole millimetre");
    }
    feasible_[i] = std::move(mm);
  }

  // Close pairs by a sweep along x: only pairs nearer than c1 in XY can break the separation.
  pairs_of_.assign(n, {});
  const double c1 = params_.separation_m;
  if (c1 > 0.0) {
    std::vector<std::uint32_t> order(n);
    std::iota(order.begin(), order.end(), 0u);
    std::sort(order.begin(), order.end(),
              [&](std::uint32_t a, std::uint32_t b) { return xy_[a].x() < xy_[b].x() || (xy_[a].x() == xy_[b].x() && a < b); });
    for (std::size_t a = 0; a < n; ++a)
      for (std::size_t b = a + 1; b < n && xy_[order[b]].x() - xy_[order[a]].x() < c1; ++b) {
        const std::uint32_t i = std::min(order[a], order[b]), j = std::max(order[a], order[b]);
        const double dxy = (xy_[i] - xy_[j]).norm();
        if (dxy >= c1) continue;
        pairs_.push_back({i, j, std::sqrt(c1 * c1 - dxy * dxy) + kSeparationMarginM});
      }
    std::sort(pairs_.begin(), pairs_.end(),
              [](const ClosePair& p, const ClosePair& q) { return p.i < q.i || (p.i == q.i && p.j < q.j); });
    for (std::size_t k = 0; k < pairs_.size(); ++k) {
      pairs_of_[pairs_[k].i].push_back(static_cast<std::uint32_t>(k));
      pairs_of_[pairs_[k].j].push_back(static_cast<std::uint32_t>(k));
    }
  }
}

std::vector<ZInterval> AltitudeConstraints::allowed(std::size_t i, const std::vector<double>& z) const {
  std::vector<ZInterval> cur = feasible_[i];
  for (std::uint32_t k : pairs_of_[i]) {
    const ClosePair& p = pairs_[k];
    const double zo = z[p.i == i ? p.j : p.i];
    // Exclude the open interval (zo − g, zo + g), keeping whole millimetres outside it.
    const double cut_lo = floor_mm(zo - p.min_dz_m), cut_hi = ceil_mm(zo + p.min_dz_m);
    std::vector<ZInterval> next;
    for (const auto& iv : cur) {
      if (iv.hi <= cut_lo || iv.lo >= cut_hi) {
        next.push_back(iv);
        continue;
      }
      if (iv.lo <= cut_lo) next.push_back({iv.lo, cut_lo});
      if (iv.hi >= cut_hi) next.push_back({cut_hi, iv.hi});
    }
    cur.swap(next);
  }
  return cur;
}

std::vector<Violation> AltitudeConstraints::check(const std::vector<double>& z) const {
  // To the millimetre: the files vantage writes (and most plans) hold millimetres, so a plan
  // written at exactly --zmax reads back up to 0.5 mm above it; that is not a violation.
  constexpr double kEps = 1e-3;
  std::vector<Violation> out;
  const std::size_t n = std::min(z.size(), xy_.size());
  for (std::size_t i = 0; i < n; ++i) {
    const double v = params_.absolute ? z[i] : z[i] - surface_z_[i];
    if (v < params_.zmin_m - kEps) out.push_back({Violation::Kind::kBelowMin, i, std::nullopt, v, params_.zmin_m});
    if (v > params_.zmax_m + kEps) out.push_back({Violation::Kind::kAboveMax, i, std::nullopt, v, params_.zmax_m});
    if (params_.clearance_m > 0.0) {
      const double q = scene_->clearance(Vec3(xy_[i].x(), xy_[i].y(), z[i]), params_.clearance_m);
      if (q < params_.clearance_m - kEps) out.push_back({Violation::Kind::kClearance, i, std::nullopt, q, params_.clearance_m});
    }
  }
  for (const auto& p : pairs_) {
    if (p.i >= n || p.j >= n) continue;
    const double d = (Vec3(xy_[p.i].x(), xy_[p.i].y(), z[p.i]) - Vec3(xy_[p.j].x(), xy_[p.j].y(), z[p.j])).norm();
    if (d < params_.separation_m - kEps) out.push_back({Violation::Kind::kSeparation, p.i, p.j, d, params_.separation_m});
  }
  return out;
}

}  // namespace vantage::optimize
