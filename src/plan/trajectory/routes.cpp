#include "routes.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "vantage/core/error.hpp"
#include "vantage/core/rng.hpp"
#include "vantage/plan/lattice.hpp"
#include "vantage/plan/tour/etsp.hpp"
#include "vantage/plan/trajectory/som.hpp"

namespace vantage::plan::trajectory::detail {

namespace {

// The ETSP order of the waypoints' ground positions, starting at waypoint 0 (p₁).
std::vector<std::size_t> etsp_order(const std::vector<Vec3>& wps, std::uint64_t seed, const Budget& budget) {
  std::vector<Vec2> xy;
  for (const Vec3& w : wps) xy.emplace_back(w.x(), w.y());
  tour::EtspOptions o;
  o.closed = true;
  o.seed = seed;
  o.budget = budget;
  return tour::etsp_tour(xy, o).order;
}

std::vector<Vec3> in_order(const std::vector<Vec3>& wps, const std::vector<std::size_t>& order) {
  std::vector<Vec3> v;
  for (std::size_t k : order) v.push_back(wps[k]);
  return v;
}

// A lower bound of a leg's flight time: horizontal and vertical motion at their top speeds
// (what the order is chosen by: a multirotor climbs slowly).
double leg_time(const Vec3& a, const Vec3& b, const VehicleLimits& lim) {
  const Vec3 d = b - a;
  return std::max(std::hypot(d.x(), d.y()) / lim.v_hor, std::abs(d.z()) / lim.v_ver);
}

double loop_time(const std::vector<Vec3>& v, const VehicleLimits& lim) {
  double t = 0.0;
  for (std::size_t k = 0; k < v.size(); ++k) t += leg_time(v[k], v[(k + 1) % v.size()], lim);
  return t;
}

// Passes of the order improvement: each is O(n²); they stop early when one finds nothing.
constexpr int kMaxOrderPasses = 50;

// The order improvement of som_route: 2-opt (reverse a stretch) and or-opt (move a run of 1–3
// visits elsewhere, either way round) on the closed loop of `visit` (p₁ stays first), by
// leg_time, while a move gains. `order` follows its visits.
void improve_order(std::vector<Vec3>& visit, std::vector<std::size_t>& order, const VehicleLimits& lim) {
  const std::size_t n = visit.size();
  if (n < 4) return;
  auto d = [&](std::size_t a, std::size_t b) { return leg_time(visit[a % n], visit[b % n], lim); };
  for (int pass = 0; pass < kMaxOrderPasses; ++pass) {
    bool gained = false;
    for (std::size_t i = 1; i + 1 < n; ++i)
      for (std::size_t j = i + 1; j < n; ++j) {
        const double delta = d(i - 1, j) + d(i, j + 1) - d(i - 1, i) - d(j, j + 1);
        if (delta < -1e-9) {
          std::reverse(visit.begin() + std::ptrdiff_t(i), visit.begin() + std::ptrdiff_t(j) + 1);
          std::reverse(order.begin() + std::ptrdiff_t(i), order.begin() + std::ptrdiff_t(j) + 1);
          gained = true;
        }
      }
    for (std::size_t len = 1; len <= 3; ++len)
      for (std::size_t i = 1; i + len <= n; ++i) {
        const std::size_t e = i + len - 1;  // the run is i..e
        const double cut = d(i - 1, i) + d(e, e + 1) - d(i - 1, e + 1);
        double best = -1e-9;
        std::size_t at = n;
        bool flip = false;
        for (std::size_t k = 0; k < n; ++k) {  // insert between k and k+1
          if (k + 1 >= i && k <= e) continue;
          const double keep = d(k, i) + d(e, k + 1), turned = d(k, e) + d(i, k + 1);
          const double base = d(k, k + 1) + cut;
          if (keep - base < best) best = keep - base, at = k, flip = false;
          if (turned - base < best) best = turned - base, at = k, flip = true;
        }
        if (at == n) continue;
        std::vector<Vec3> run_v(visit.begin() + std::ptrdiff_t(i), visit.begin() + std::ptrdiff_t(e) + 1);
        std::vector<std::size_t> run_o(order.begin() + std::ptrdiff_t(i), order.begin() + std::ptrdiff_t(e) + 1);
        if (flip) std::reverse(run_v.begin(), run_v.end()), std::reverse(run_o.begin(), run_o.end());
        visit.erase(visit.begin() + std::ptrdiff_t(i), visit.begin() + std::ptrdiff_t(e) + 1);
        order.erase(order.begin() + std::ptrdiff_t(i), order.begin() + std::ptrdiff_t(e) + 1);
        const std::size_t pos = at < i ? at + 1 : at + 1 - len;
        visit.insert(visit.begin() + std::ptrdiff_t(pos), run_v.begin(), run_v.end());
        order.insert(order.begin() + std::ptrdiff_t(pos), run_o.begin(), run_o.end());
        gained = true;
      }
    if (!gained) break;
  }
}

// More LIO where time allows: sweeps over pairs of joints after the single-joint sweeps, while a
// sweep saves at least kPairSweepGain of the time and the chain is small enough that each sweep
// stays cheap (the pairs cost about 2× a single sweep: measured 0.4 s per sweep at 100 joints).
constexpr int kMaxPairSweeps = 4;
constexpr double kPairSweepGain = 2e-3;
constexpr std::size_t kPairSweepMaxJoints = 400;

}  // namespace

Route som_route(const std::vector<Vec3>& wps, const TrajectoryParams& p) {
  SomParams s;
  s.delta_m = p.delta_m;
  s.seed = p.seed;
  s.budget = p.budget;
  // The map learns in time-scaled space: a metre of climb counts v_hor / v_ver metres, so that
  // the order it finds is short in flight time, not in distance (a multirotor climbs slowly).
  const double zscale = p.limits.v_hor / p.limits.v_ver;
  std::vector<Vec3> scaled;
  for (const Vec3& w : wps) scaled.emplace_back(w.x(), w.y(), w.z() * zscale);
  SomTour t = som_tour(scaled, s);
  for (Vec3& v : t.visit) v.z() /= zscale;
  // The order improvement: the map's order polished by 2-opt and or-opt in flight time; without
  // δ the polished ETSP order competes (the SOM's ring can fold where a local search would not).
  improve_order(t.visit, t.order, p.limits);
  if (p.delta_m == 0.0 && wps.size() > 3) {
    std::vector<std::size_t> order = etsp_order(wps, p.seed, p.budget);
    std::vector<Vec3> visit = in_order(wps, order);
    improve_order(visit, order, p.limits);
    if (loop_time(visit, p.limits) < loop_time(t.visit, p.limits) - 1e-9) t.visit = visit, t.order = order;
  }
  Route r{t.order, wps, initial_chain(t.visit, true)};
  r.chain = optimise_chain(r.chain, p.limits, p.periodic, p.lio);
  if (p.lio.sweeps > 0 && r.chain.joints.size() <= kPairSweepMaxJoints) {
    LioParams pairs = p.lio;
    pairs.window = 2;
    pairs.sweeps = 1;
    double before = travel_time(r.chain, p.limits, p.periodic, p.lio.ds_m);
    for (int k = 0; k < kMaxPairSweeps; ++k) {
      r.chain = optimise_chain(r.chain, p.limits, p.periodic, pairs);
      const double after = travel_time(r.chain, p.limits, p.periodic, p.lio.ds_m);
      if (!(after < before * (1.0 - kPairSweepGain))) break;
      before = after;
    }
  }
  return r;
}

Route tos_route(const site::Site& site, const std::vector<Vec3>& wps, const TrajectoryParams& p) {
  double altitude = p.tos_altitude_m;
  if (!std::isfinite(altitude)) {
    altitude = 0.0;
    for (const Vec3& w : wps) altitude += w.z() / double(wps.size());
  }
  // Occlusion-unaware: the footprint of a flat ground at the lowest surface of the site.
  const double ground = site.scene.bounds().min.z();
  if (!(altitude > ground)) throw_usage_error("`tos_altitude` must be above the lowest surface of the site");
  LatticeParams lp;
  lp.height_m = altitude - ground;
  lp.fov_deg = p.fov_deg;
  lp.seed = p.seed;
  lp.trials = 64;
  const LatticeResult lattice = plan_lattice(site.area, lp);
  Route r;
  // p₁ stays the start: the operator takes off where the other methods do.
  r.waypoints.push_back(wps.front());
  for (const Vec2& q : lattice.xy) r.waypoints.emplace_back(q.x(), q.y(), altitude);
  if (r.waypoints.size() < 2) r.waypoints.push_back(Vec3(wps.front().x(), wps.front().y(), altitude));
  r.order = etsp_order(r.waypoints, p.seed, p.budget);
  r.chain = optimise_chain(initial_chain(in_order(r.waypoints, r.order), true), p.limits, p.periodic, p.lio);
  return r;
}

Route alternating_route(const std::vector<Vec3>& wps, const TrajectoryParams& p) {
  Route r;
  r.waypoints = wps;
  r.order = etsp_order(wps, p.seed, p.budget);
  const std::vector<Vec3> v = in_order(wps, r.order);
  BezierChain chain = initial_chain(v, true);
  const std::size_t n = v.size();
  // Legs 0→1, 2→3, … straight: both ends along the chord, control points on it. An odd loop's
  // last joint heads to the first.
  for (std::size_t k = 0; k < n; k += 2) {
    const std::size_t m = (k + 1) % n;
    const Vec3 chord = v[m] - v[k];
    set_direction(chain.joints[k], chord);
    if (m != 0) set_direction(chain.joints[m], chord);
    chain.joints[k].l_out = chord.norm() / 3.0;
    if (m != 0) chain.joints[m].l_in = chord.norm() / 3.0;
  }
  r.chain = chain;
  return r;
}

namespace {

// One individual of the EA: an order (p₁ first) and, per position, a heading offset from the
// bisector, a climb and a tangent-length factor.
struct Genome {
  std::vector<std::size_t> order;
  std::vector<double> dtheta, psi, factor;
  double time = INFINITY;
};

BezierChain chain_of(const std::vector<Vec3>& wps, const Genome& g) {
  BezierChain c = initial_chain(in_order(wps, g.order), true);
  const std::size_t n = c.joints.size();
  for (std::size_t k = 0; k < n; ++k) {
    Joint& j = c.joints[k];
    j.theta += g.dtheta[k];
    j.psi = g.psi[k];
    const double in = (j.p - c.joints[(k + n - 1) % n].p).norm(), out = (c.joints[(k + 1) % n].p - j.p).norm();
    j.l_in = g.factor[k] * in;
    j.l_out = g.factor[k] * out;
  }
  return c;
}

void evaluate(const std::vector<Vec3>& wps, Genome& g, const TrajectoryParams& p) {
  g.time = travel_time(chain_of(wps, g), p.limits, p.periodic, 0.5);
}

// Order crossover on positions 1..n-1 (p₁ stays first).
std::vector<std::size_t> order_crossover(const std::vector<std::size_t>& a, const std::vector<std::size_t>& b, Rng& rng) {
  const std::size_t n = a.size();
  std::vector<std::size_t> child(n, n);
  child[0] = 0;
  std::size_t i = 1 + rng.below(n - 1), j = 1 + rng.below(n - 1);
  if (i > j) std::swap(i, j);
  std::vector<char> used(n, 0);
  used[0] = 1;
  for (std::size_t k = i; k <= j; ++k) child[k] = a[k], used[a[k]] = 1;
  std::size_t pos = 1;
  for (std::size_t k = 1; k < n; ++k) {
    if (used[b[k]]) continue;
    while (pos >= i && pos <= j) ++pos;
    child[pos++] = b[k];
  }
  return child;
}

}  // namespace

Route ea_route(const std::vector<Vec3>& wps, const TrajectoryParams& p) {
  const std::size_t n = wps.size();
  Rng rng(p.seed);
  auto fresh = [&](std::vector<std::size_t> order) {
    Genome g;
    g.order = std::move(order);
    g.dtheta.assign(n, 0.0);
    g.psi.assign(n, 0.0);
    g.factor.assign(n, 1.0 / 3.0);
    return g;
  };
  std::vector<Genome> pop;
  pop.push_back(fresh(etsp_order(wps, p.seed, p.budget)));  // the seed individual: ETSP order, bisectors
  while (pop.size() < std::size_t(p.ea_population)) {
    std::vector<std::size_t> order(n);
    std::iota(order.begin(), order.end(), 0);
    for (std::size_t k = n - 1; k > 1; --k) std::swap(order[k], order[1 + rng.below(k)]);
    Genome g = fresh(order);
    for (std::size_t k = 0; k < n; ++k) g.dtheta[k] = rng.uniform(-0.5, 0.5), g.factor[k] = rng.uniform(0.2, 0.5);
    pop.push_back(std::move(g));
  }
  for (Genome& g : pop) evaluate(wps, g, p);
  auto better = [](const Genome& a, const Genome& b) { return a.time < b.time; };
  auto tournament = [&]() -> const Genome& {
    const Genome* best = &pop[rng.below(pop.size())];
    for (int t = 0; t < 2; ++t) {
      const Genome& c = pop[rng.below(pop.size())];
      if (c.time < best->time) best = &c;
    }
    return *best;
  };
  for (int gen = 0; gen < p.ea_generations; ++gen) {
    std::stable_sort(pop.begin(), pop.end(), better);
    std::vector<Genome> next(pop.begin(), pop.begin() + 2);  // elitism
    while (next.size() < pop.size()) {
      const Genome& a = tournament();
      const Genome& b = tournament();
      Genome c = a;
      if (n > 3) c.order = order_crossover(a.order, b.order, rng);
      for (std::size_t k = 0; k < n; ++k)
        if (rng.uniform(0, 1) < 0.5) c.dtheta[k] = b.dtheta[k], c.psi[k] = b.psi[k], c.factor[k] = b.factor[k];
      if (n > 3 && rng.uniform(0, 1) < 0.3) {  // 2-opt segment reversal
        std::size_t i = 1 + rng.below(n - 1), j = 1 + rng.below(n - 1);
        if (i > j) std::swap(i, j);
        std::reverse(c.order.begin() + std::ptrdiff_t(i), c.order.begin() + std::ptrdiff_t(j) + 1);
      }
      const std::size_t k = rng.below(n);
      c.dtheta[k] = std::clamp(c.dtheta[k] + rng.uniform(-0.3, 0.3), -M_PI / 3, M_PI / 3);
      c.psi[k] = std::clamp(c.psi[k] + rng.uniform(-0.1, 0.1), -M_PI / 3, M_PI / 3);
      c.factor[k] = std::clamp(c.factor[k] + rng.uniform(-0.1, 0.1), 0.05, 0.9);
      evaluate(wps, c, p);
      next.push_back(std::move(c));
    }
    pop = std::move(next);
  }
  const Genome& best = *std::min_element(pop.begin(), pop.end(), better);
  return {best.order, wps, chain_of(wps, best)};
}

}  // namespace vantage::plan::trajectory::detail
