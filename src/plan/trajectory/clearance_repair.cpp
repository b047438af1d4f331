#include <algorithm>
#include <cmath>

#include "routes.hpp"
#include "vantage/core/parallel.hpp"
#include "vantage/scene/path_clearance.hpp"

namespace vantage::plan::trajectory::detail {

namespace {

constexpr int kRepairPasses = 6;
constexpr double kViaMarginM = 1.0;  // above the obstacle's top plus the clearance

CurveClearance check_curve(const scene::Scene& scene, const BezierChain& chain, std::size_t k, double required) {
  const auto c = chain.control(k);
  // |Γ'(t)| ≤ 3 max |P_{i+1} − P_i| (the derivative is a quadratic Bézier on those differences).
  double bound = 0.0;
  for (int i = 0; i < 3; ++i) bound = std::max(bound, 3.0 * (c[i + 1] - c[i]).norm());
  const auto r = scene::path_clearance(
      scene, [&](double u) { return chain.point(k, u); }, bound, required, std::max(kClearanceSearchRadiusM, 2.0 * required));
  CurveClearance out{k, r.min_clearance_m, r.certified_m, r.at, r.violated, r.intersects, false};
  if (r.violated)
    out.waypoint_too_close = scene.clearance(chain.joints[k].p, required) < required ||
                             scene.clearance(chain.joints[chain.end_joint(k)].p, required) < required;
  return out;
}

// The highest surface within `radius` of (x, y), on a small grid: what a via point must clear.
double highest_surface_near(const scene::Scene& scene, const Vec3& q, double radius) {
  double top = -INFINITY;
  for (int i = -2; i <= 2; ++i)
    for (int j = -2; j <= 2; ++j)
      if (const auto h = scene.top_surface(q.x() + radius * i / 2.0, q.y() + radius * j / 2.0))
        top = std::max(top, h->position.z());
  return top;
}

}  // namespace

void set_direction(Joint& joint, const Vec3& d) {
  joint.theta = std::atan2(d.y(), d.x());
  joint.psi = std::atan2(d.z(), std::hypot(d.x(), d.y()));
}

std::vector<CurveClearance> check_and_repair(const scene::Scene& scene, BezierChain& chain, std::vector<int>& joint_visit,
                                             double required, std::size_t max_vias, std::size_t& vias) {
  std::vector<CurveClearance> result;
  for (int pass = 0;; ++pass) {
    const std::size_t n = chain.curves();
    result.assign(n, {});
    parallel_for(n, 1, [&](std::size_t b, std::size_t e) {
      for (std::size_t k = b; k < e; ++k) result[k] = check_curve(scene, chain, k, required);
    });
    if (pass == kRepairPasses || vias >= max_vias) return result;
    // Vias go in from the last curve down, so that earlier indices stay valid.
    bool inserted = false;
    for (std::size_t k = n; k-- > 0 && vias < max_vias;) {
      const CurveClearance& c = result[k];
      if (!c.violated) continue;
      const Vec3 a = chain.joints[k].p, b = chain.joints[chain.end_joint(k)].p;
      // A waypoint that is itself too close cannot be repaired by the path: left as reported.
      if (c.waypoint_too_close) continue;
      const double top = highest_surface_near(scene, c.at, required + kViaMarginM);
      const double z = std::max(c.at.z(), (std::isfinite(top) ? top : c.at.z()) + required + kViaMarginM);
      Joint via;
      via.p = Vec3(c.at.x(), c.at.y(), z);
      const Vec3 chord = b - a;
      set_direction(via, Vec3(chord.x(), chord.y(), 0.0));
      via.l_in = (via.p - a).norm() / 3.0;
      via.l_out = (b - via.p).norm() / 3.0;
      chain.joints[k].l_out = std::min(chain.joints[k].l_out, via.l_in);
      chain.joints[chain.end_joint(k)].l_in = std::min(chain.joints[chain.end_joint(k)].l_in, via.l_out);
      chain.joints.insert(chain.joints.begin() + std::ptrdiff_t(k + 1), via);
      joint_visit.insert(joint_visit.begin() + std::ptrdiff_t(k + 1), -1);
      ++vias;
      inserted = true;
    }
    if (!inserted) return result;
  }
}

}  // namespace vantage::plan::trajectory::detail
