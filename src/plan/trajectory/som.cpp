#include "vantage/plan/trajectory/som.hpp"
#include "vantage/core/budget.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <string>

#include "vantage/core/error.hpp"
#include "vantage/core/rng.hpp"

namespace vantage::plan::trajectory {

namespace {

// Algorithm 2, line 2: the initial gain γ = 12.41 n + 0.6.
constexpr double kGainPerPoint = 12.41;
constexpr double kGainOffset = 0.6;
// Eq. 15: the neighbourhood function is zero from a ring distance of 0.2 M on.
constexpr double kNeighbourhoodShare = 0.2;
// The initial loop around p₁: a horizontal circle whose radius is this share of
// the points' extent (small, so that the ring starts at p₁ as the paper's line
// 1 says, but not degenerate).
constexpr double kInitialRadiusShare = 0.1;
// Termination: every winner is this close to its s_p (inside its δ-sphere up to
// it). A share of the points' extent, so the test scales with the scene (1 mm
// on a 1 km scene).
constexpr double kNegligibleShare = 1e-6;

struct Neuron {
  Vec3 pos;
  std::ptrdiff_t winner_of = -1;  // the point this neuron won this epoch, −1: none
};

/// The point of p's closed δ-ball nearest to x (eq. 14's s_p): x itself when
/// inside.
Vec3 nearest_in_ball(const Vec3& p, double delta, const Vec3& x) {
  const Vec3 d = x - p;
  const double r = d.norm();
  if (r <= delta) return x;
  return p + d * (delta / r);
}

}  // namespace

void SomParams::validate() const {
  if (!(delta_m >= 0.0) || !std::isfinite(delta_m)) throw_usage_error("`delta` must be a distance >= 0 (metres)");
  if (max_epochs < 1) throw_usage_error("the SOM needs at least 1 epoch (i_max)");
  if (!(mu > 0.0 && mu <= 1.0)) throw_usage_error("the SOM learning rate mu must be in (0, 1]");
  if (!(eta >= 0.0 && eta < 1.0)) throw_usage_error("the SOM gain decreasing rate eta must be in [0, 1)");
  if (!(gain0 >= 0.0) || !std::isfinite(gain0)) throw_usage_error("the SOM initial gain must be >= 0 (0: the paper's)");
}

SomTour som_tour(const std::vector<Vec3>& points, const SomParams& params) {
  params.validate();
  const std::size_t n = points.size();
  Aabb3 box;
  for (std::size_t i = 0; i < n; ++i) {
    if (!points[i].allFinite()) {
      throw Error(ErrorCategory::kInput, "waypoint " + std::to_string(i + 1) + " has a non-finite coordinate");
    }
    box.extend(points[i]);
  }
  SomTour tour;
  const auto delta_of = [&](std::size_t p) { return p == 0 ? 0.0 : params.delta_m; };
  if (n <= 2) {  // every order is the same loop
    for (std::size_t i = 0; i < n; ++i) tour.order.push_back(i), tour.visit.push_back(points[i]);
    return tour;
  }
  const double extent = std::max(box.size().norm(), 1e-9);
  const double negligible = kNegligibleShare * extent;

  // Line 1: the loop of n neurons around p₁.
  std::vector<Neuron> ring(n);
  const double r0 = kInitialRadiusShare * extent;
  for (std::size_t i = 0; i < n; ++i) {
    const double a = 2.0 * M_PI * static_cast<double>(i) / static_cast<double>(n);
    ring[i].pos = points[0] + Vec3(r0 * std::cos(a), r0 * std::sin(a), 0.0);
  }
  double gain = params.gain0 > 0.0 ? params.gain0 : kGainPerPoint * static_cast<double>(n) + kGainOffset;
  std::vector<std::size_t> perm(n);
  std::iota(perm.begin(), perm.end(), std::size_t{0});
  Rng rng(params.seed);

  int epoch = 0;
  while (epoch < params.max_epochs && !params.budget.spent()) {  // --max-seconds: the ring so far
    ++epoch;
    // Π(P): a fresh random permutation each epoch (Fisher–Yates).
    for (std::size_t i = n - 1; i > 0; --i) std::swap(perm[i], perm[rng.below(i + 1)]);
    for (Neuron& v : ring) v.winner_of = -1;
    const double g2 = gain * gain;
    for (std::size_t p : perm) {
      // The winner: the nearest neuron not yet a winner this epoch (ties: the
      // lower index).
      std::size_t w = 0;
      double best = std::numeric_limits<double>::infinity();
      for (std::size_t j = 0; j < ring.size(); ++j) {
        if (ring[j].winner_of >= 0) continue;
        const double d2 = (ring[j].pos - points[p]).squaredNorm();
        if (d2 < best) best = d2, w = j;
      }
      const Vec3 sp = nearest_in_ball(points[p], delta_of(p), ring[w].pos);
      // A new neuron at the winner becomes p's winner; it goes on the side of
      // the neighbour nearer to p, so the ring does not fold back on itself
      // there.
      const std::size_t m = ring.size();
      const std::size_t prev = (w + m - 1) % m, next = (w + 1) % m;
      const bool after = (ring[next].pos - points[p]).squaredNorm() <= (ring[prev].pos - points[p]).squaredNorm();
      const std::size_t at = after ? w + 1 : w;
      ring.insert(ring.begin() + static_cast<std::ptrdiff_t>(at), Neuron{ring[w].pos, static_cast<std::ptrdiff_t>(p)});
      // Eq. 14–15: the winner and its ring neighbours (d < 0.2 M) move toward
      // s_p.
      const std::size_t mm = ring.size();
      const double cut = kNeighbourhoodShare * static_cast<double>(mm);
      for (std::size_t d = 0; static_cast<double>(d) < cut && 2 * d <= mm; ++d) {
        const double f = params.mu * std::exp(-static_cast<double>(d * d) / g2);
        Neuron& a = ring[(at + d) % mm];
        a.pos += f * (sp - a.pos);
        if (d == 0 || 2 * d == mm) continue;
        Neuron& b = ring[(at + mm - d) % mm];
        b.pos += f * (sp - b.pos);
      }
    }
    // Line 8: the non-winners leave the ring; n neurons remain, one per point.
    ring.erase(std::remove_if(ring.begin(), ring.end(), [](const Neuron& v) { return v.winner_of < 0; }), ring.end());
    gain *= 1.0 - params.eta;  // line 9
    double worst = 0.0;
    for (const Neuron& v : ring) {
      const auto p = static_cast<std::size_t>(v.winner_of);
      worst = std::max(worst, (v.pos - points[p]).norm() - delta_of(p));
    }
    if (worst <= negligible) break;
  }

  // The tour from p₁'s winner along the ring; each point visited at the point
  // of its δ-sphere nearest to its winner (p₁ itself, δ = 0 there).
  std::size_t start = 0;
  for (std::size_t j = 0; j < ring.size(); ++j)
    if (ring[j].winner_of == 0) start = j;
  for (std::size_t k = 0; k < n; ++k) {
    const Neuron& v = ring[(start + k) % n];
    const auto p = static_cast<std::size_t>(v.winner_of);
    tour.order.push_back(p);
    tour.visit.push_back(p == 0 ? points[0] : nearest_in_ball(points[p], params.delta_m, v.pos));
  }
  tour.epochs = epoch;
  return tour;
}

}  // namespace vantage::plan::trajectory
