#pragma once
// Chains built in code for the plan/trajectory tests.
#include <cmath>
#include <vector>

#include "vantage/core/rng.hpp"
#include "vantage/plan/trajectory/bezier.hpp"

namespace vantage::test {

/// A curvy closed chain through n random joints in a box: headings within ±60°
/// of the bisector of the chords, climbs within ±25°, tangent lengths 0.2–0.4
/// of the adjacent chords.
inline plan::trajectory::BezierChain
random_curvy_chain(std::uint64_t seed, int n, double box_xy, double box_z) {
  Rng rng(seed);
  plan::trajectory::BezierChain chain;
  chain.closed = true;
  for (int i = 0; i < n; ++i) {
    plan::trajectory::Joint j;
    j.p = Vec3(rng.uniform(0, box_xy), rng.uniform(0, box_xy),
               rng.uniform(0, box_z));
    chain.joints.push_back(j);
  }
  for (int i = 0; i < n; ++i) {
    plan::trajectory::Joint &j = chain.joints[i];
    const Vec3 &prev = chain.joints[(i + n - 1) % n].p;
    const Vec3 &next = chain.joints[(i + 1) % n].p;
    const Vec3 bis = (j.p - prev).normalized() + (next - j.p).normalized();
    j.theta = std::atan2(bis.y(), bis.x()) + rng.uniform(-M_PI / 3, M_PI / 3);
    j.psi = rng.uniform(-25.0, 25.0) * M_PI / 180.0;
    j.l_in = rng.uniform(0.2, 0.4) * (j.p - prev).norm();
    j.l_out = rng.uniform(0.2, 0.4) * (next - j.p).norm();
  }
  return chain;
}

/// n random points in [0, xy]² × [10, 10 + z].
inline std::vector<Vec3> random_points(std::uint64_t seed, int n, double xy,
                                       double z) {
  Rng rng(seed);
  std::vector<Vec3> p;
  for (int i = 0; i < n; ++i)
    p.emplace_back(rng.uniform(0, xy), rng.uniform(0, xy),
                   rng.uniform(10, 10 + z));
  return p;
}

/// An open two-joint straight leg from a along unit direction dir, length len.
inline plan::trajectory::BezierChain straight_leg(const Vec3 &a,
                                                  const Vec3 &dir, double len,
                                                  double l_out_share,
                                                  double l_in_share) {
  plan::trajectory::BezierChain chain;
  chain.closed = false;
  plan::trajectory::Joint j0, j1;
  j0.p = a;
  j1.p = a + len * dir;
  j0.theta = j1.theta = std::atan2(dir.y(), dir.x());
  j0.psi = j1.psi = std::asin(dir.z());
  j0.l_out = l_out_share * len;
  j1.l_in = l_in_share * len;
  chain.joints = {j0, j1};
  return chain;
}

} // namespace vantage::test
