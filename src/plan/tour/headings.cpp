#include "vantage/plan/tour/headings.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numeric>

#include "vantage/core/budget.hpp"
#include "vantage/core/error.hpp"

namespace vantage::plan::tour {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// Closed neighbourhood tours: start candidates tried per sweep, and the most sweeps. A sweep's
// Dubins lengths are shared by its starts, so 32 starts cost little more than one (measured on
// 1 000 random waypoints: a sweep of 19 starts 2.3 s, an open pass 1.7 s); 4 sweeps bound the
// closed search at about seven open passes whatever C is.
constexpr std::size_t kStartsPerSweep = 32;
constexpr int kMaxStartSweeps = 4;

void check(const std::vector<Vec2>& points, const std::vector<std::size_t>& order, double rho) {
  if (!(rho > 0.0) || !std::isfinite(rho)) throw_usage_error("`turn_radius` must be a positive number of metres");
  if (order.size() < 2) throw_usage_error("a tour needs at least two waypoints");
  for (std::size_t k : order)
    if (k >= points.size()) throw Error(ErrorCategory::kInternal, "tour order names a point that does not exist");
}

double direction(const Vec2& a, const Vec2& b) { return std::atan2(b.y() - a.y(), b.x() - a.x()); }

Pose2 pose(const Vec2& p, double theta) { return {p.x(), p.y(), theta}; }

// The candidate poses of one order position, grouped by where they are: the waypoint first,
// then each boundary sample, every one with the same list of headings.
struct Level {
  std::vector<Pose2> pose;
  std::vector<Vec2> unit;            // (cos θ, sin θ) of each pose
  std::vector<std::uint32_t> group;  // each pose's index into `position`
  std::vector<Vec2> position;
};
// An exact sweep past its budget: it has no tour before its last level, so the caller falls back
// to the tour it already has (dp_headings: the alternating headings on the same order).
struct SweepStopped {};

// One level per order position, and the budget the sweeps over them check.
struct Candidates : std::vector<Level> {
  using std::vector<Level>::vector;
  Budget budget;
};

// Candidate headings at position p for order position k: the uniform grid, then the directions
// from p towards the next waypoint and from the previous waypoint towards p (at the waypoint
// itself, that is where the alternating algorithm puts them).
void add_position(Level& level, const Vec2& p, const std::vector<Vec2>& pts, const std::vector<std::size_t>& order, std::size_t k,
                  int headings, bool closed) {
  const std::size_t n = order.size();
  const auto g = static_cast<std::uint32_t>(level.position.size());
  level.position.push_back(p);
  auto add = [&](double theta) {
    level.pose.push_back(pose(p, theta));
    level.unit.emplace_back(std::cos(theta), std::sin(theta));
    level.group.push_back(g);
  };
  for (int h = 0; h < headings; ++h) add(2.0 * M_PI * h / headings);
  if (k + 1 < n || closed) add(direction(p, pts[order[(k + 1) % n]]));
  if (k > 0 || closed) add(direction(pts[order[(k + n - 1) % n]], p));
}

// dp_headings' candidates: every heading at the waypoint. Then, for δ > 0, the same headings at
// each boundary sample; the waypoint's come first so that dp_headings' choice is among them.
Candidates candidates(const std::vector<Vec2>& pts, const std::vector<std::size_t>& order, int headings, double delta,
                      int boundary_samples, bool closed, const Budget& budget) {
  const std::size_t n = order.size();
  Candidates cand(n);
  cand.budget = budget;
  for (std::size_t k = 0; k < n; ++k) {
    const Vec2& c = pts[order[k]];
    add_position(cand[k], c, pts, order, k, headings, closed);
    if (delta > 0.0)
      for (int b = 0; b < boundary_samples; ++b) {
        const double phi = 2.0 * M_PI * b / boundary_samples;
        add_position(cand[k], c + delta * Vec2(std::cos(phi), std::sin(phi)), pts, order, k, headings, closed);
      }
  }
  return cand;
}

// How far a heading deviates from a chord's direction: x ∈ [0, π], kept as sin x and x − sin x.
struct Turn {
  double sin_x = 0.0, excess = 0.0;
};

Turn turn(const Vec2& heading, const Vec2& chord_unit) {
  const double s = std::abs(heading.x() * chord_unit.y() - heading.y() * chord_unit.x());
  const double c = heading.dot(chord_unit);
  return {s, std::atan2(s, c) - s};
}

// A lower bound on the Dubins length over a chord of length d, from the deviations of the two
// headings from it (two atan2 per pair, computed once per position pair and heading, instead of
// the six words). Project the path on the chord's direction: its progress is ∫cos ψ ds, ψ the
// heading's deviation. The heading turns at most 1/ρ per metre, so ψ stays at least x − s/ρ from
// 0 (mod 2π) after s metres, and at least y − (L − s)/ρ before the end. Integrating cos of that
// envelope, a path of length L progresses at most ρ(sin x + sin y) + max(0, L − ρ(x + y)); with
// one end's ramp alone, ρ sin x + max(0, L − ρx). Where d exceeds the turns' progress, the
// length makes up the difference: L ≥ d + ρ(x − sin x) + ρ(y − sin y), or the one-ended
// d + ρ(x − sin x). Otherwise only the chord: L ≥ d.
double dubins_lower_bound(double d, const Turn& a, const Turn& b, double rho) {
  if (d > rho * (a.sin_x + b.sin_x)) return d + rho * (a.excess + b.excess);
  double bound = d;
  if (d > rho * a.sin_x) bound = std::max(bound, d + rho * a.excess);
  if (d > rho * b.sin_x) bound = std::max(bound, d + rho * b.excess);
  return bound;
}

// One dynamic programme along the order for a batch of start states: start_cost[s][i] is the
// cost of batch member s at candidate i of position 0 (∞: not allowed). Each pair's Dubins
// length is computed once for the whole batch, and only when it could improve some member: per
// target, sources are taken in increasing order of their cost plus dubins_lower_bound, and the
// scan stops when that exceeds every member's best so far. Ties go to the lower source index,
// as a plain scan in index order gives them, so the order and the stop never change the result
// — only the number of Dubins lengths computed (15 % of the pairs on 1 000 random waypoints
// with 162 candidates each, a quarter with dp_headings' 18).
struct Sweep {
  std::size_t starts = 0;
  std::vector<double> last;                     // [s · C_{n−1} + j]: best cost at the last position
  std::vector<std::vector<std::int32_t>> from;  // [k][s · C_k + j], k ≥ 1: candidate at k − 1
};

// Margin added to the skipping tests: far above the rounding of the costs (~1e-16 relative), so
// a skipped pair is strictly worse than the member's best and could not even tie it.
double slack(double cost) { return 1e-9 * (1.0 + std::abs(cost)); }

Sweep sweep(const Candidates& cand, const std::vector<std::vector<double>>& start_cost, double rho) {
  const std::size_t n = cand.size(), starts = start_cost.size();
  Sweep w;
  w.starts = starts;
  w.from.resize(n);
  std::vector<double> cur, next, key, chord;
  std::vector<Vec2> chord_unit;
  std::vector<Turn> leave, arrive;
  std::vector<std::size_t> sources;
  std::vector<std::pair<double, std::uint32_t>> queue;
  for (const auto& sc : start_cost) cur.insert(cur.end(), sc.begin(), sc.end());
  for (std::size_t k = 1; k < n; ++k) {
    const Level &from_level = cand[k - 1], &to_level = cand[k];
    const std::size_t ci = from_level.pose.size(), cj = to_level.pose.size();
    const std::size_t gi = from_level.position.size(), gj = to_level.position.size();
    // Chords between the two levels' positions and every heading's deviation from the chords it
    // can fly.
    chord.assign(gi * gj, 0.0);
    chord_unit.assign(gi * gj, Vec2::Zero());
    for (std::size_t a = 0; a < gi; ++a)
      for (std::size_t b = 0; b < gj; ++b) {
        const Vec2 v = to_level.position[b] - from_level.position[a];
        chord[a * gj + b] = v.norm();
        if (chord[a * gj + b] > 0.0) chord_unit[a * gj + b] = v / chord[a * gj + b];
      }
    leave.resize(ci * gj);
    for (std::size_t i = 0; i < ci; ++i)
      for (std::size_t b = 0; b < gj; ++b) leave[i * gj + b] = turn(from_level.unit[i], chord_unit[from_level.group[i] * gj + b]);
    arrive.resize(gi * cj);
    for (std::size_t a = 0; a < gi; ++a)
      for (std::size_t j = 0; j < cj; ++j) arrive[a * cj + j] = turn(to_level.unit[j], chord_unit[a * gj + to_level.group[j]]);

    key.assign(ci, kInf);
    sources.clear();
    for (std::size_t i = 0; i < ci; ++i) {
      for (std::size_t s = 0; s < starts; ++s) key[i] = std::min(key[i], cur[s * ci + i]);
      if (std::isfinite(key[i])) sources.push_back(i);
    }
    // An exact sweep has no tour before its last level: past its budget it gives up (one clock
    // read per level).
    if (cand.budget.exceeded()) throw SweepStopped{};
    next.assign(starts * cj, kInf);
    w.from[k].assign(starts * cj, -1);
    for (std::size_t j = 0; j < cj; ++j) {
      const std::size_t b = to_level.group[j];
      // Sources by lower bound on what they reach j at, the lowest first (a heap: usually only a
      // few are taken before the bound passes the best so far).
      queue.clear();
      for (std::size_t i : sources) {
        const std::size_t a = from_level.group[i];
        queue.emplace_back(key[i] + dubins_lower_bound(chord[a * gj + b], leave[i * gj + b], arrive[a * cj + j], rho),
                           static_cast<std::uint32_t>(i));
      }
      std::make_heap(queue.begin(), queue.end(), std::greater<>());
      double worst = kInf;  // the largest best-so-far over the members at j
      while (!queue.empty()) {
        std::pop_heap(queue.begin(), queue.end(), std::greater<>());
        const auto [reach, i] = queue.back();
        queue.pop_back();
        if (reach > worst + slack(worst)) break;  // no member gains from this source or any later one
        const double bound = reach - key[i];
        if (starts > 1) {  // the same test member by member: their costs differ by their starts
          bool any = false;
          for (std::size_t s = 0; s < starts && !any; ++s) {
            const double best = next[s * cj + j];
            any = cur[s * ci + i] + bound <= best + slack(best);
          }
          if (!any) continue;
        }
        const double leg = dubins_length(from_level.pose[i], to_level.pose[j], rho);
        bool improved = false;
        for (std::size_t s = 0; s < starts; ++s) {
          const double c = cur[s * ci + i] + leg;
          double& out = next[s * cj + j];
          std::int32_t& came = w.from[k][s * cj + j];
          if (c < out || (c == out && static_cast<std::int32_t>(i) < came))
            out = c, came = static_cast<std::int32_t>(i), improved = true;
        }
        if (improved) {
          worst = -kInf;
          for (std::size_t s = 0; s < starts; ++s) worst = std::max(worst, next[s * cj + j]);
        }
      }
    }
    cur.swap(next);
  }
  w.last = std::move(cur);
  return w;
}

// The candidate index at every position of batch member s ending at candidate `last`.
std::vector<std::size_t> back_track(const Sweep& w, const Candidates& cand, std::size_t s, std::size_t last) {
  const std::size_t n = cand.size();
  std::vector<std::size_t> idx(n);
  idx[n - 1] = last;
  for (std::size_t k = n - 1; k > 0; --k) idx[k - 1] = static_cast<std::size_t>(w.from[k][s * cand[k].pose.size() + idx[k]]);
  return idx;
}

// A tour as a candidate index per position, and its length.
struct Choice {
  double length_m = kInf;
  std::vector<std::size_t> index;
};

// The best open path: free start, free end. Ties go to the earlier candidate.
Choice best_open(const Candidates& cand, double rho) {
  const Sweep w = sweep(cand, {std::vector<double>(cand[0].pose.size(), 0.0)}, rho);
  Choice best;
  std::size_t arg = 0;
  for (std::size_t j = 0; j < w.last.size(); ++j)
    if (w.last[j] < best.length_m) best.length_m = w.last[j], arg = j;
  best.index = back_track(w, cand, 0, arg);
  return best;
}

// The best loop whose start (and end) is one of `starts` (indices into cand[0]), in one sweep.
// Ties go to the earlier start, then the earlier last candidate.
Choice best_loop(const Candidates& cand, const std::vector<std::size_t>& starts, double rho) {
  const std::size_t n = cand.size(), c0 = cand[0].pose.size(), cn = cand[n - 1].pose.size();
  std::vector<std::vector<double>> start_cost(starts.size(), std::vector<double>(c0, kInf));
  for (std::size_t s = 0; s < starts.size(); ++s) start_cost[s][starts[s]] = 0.0;
  const Sweep w = sweep(cand, start_cost, rho);
  Choice best;
  std::size_t arg_s = 0, arg_j = 0;
  for (std::size_t s = 0; s < starts.size(); ++s)
    for (std::size_t j = 0; j < cn; ++j) {
      const double c = w.last[s * cn + j] + dubins_length(cand[n - 1].pose[j], cand[0].pose[starts[s]], rho);
      if (c < best.length_m) best.length_m = c, arg_s = s, arg_j = j;
    }
  if (std::isfinite(best.length_m)) best.index = back_track(w, cand, arg_s, arg_j);
  return best;
}

// The closed search of dp_neighbourhoods (its doc comment): from the incumbent `incumbent`
// (dp_headings' tour), starts in batches, lowest bound first, until no start left has a bound
// below the best loop found (`exact`) or the sweeps run out.
Choice search_loop(const Candidates& cand, double rho, Choice incumbent, bool& exact) {
  const std::size_t n = cand.size(), c0 = cand[0].pose.size(), cn = cand[n - 1].pose.size();
  // Two lower bounds on the best loop through each start s, from open passes that free one end:
  // arriving — the best path from any start to each last candidate, plus the closing leg to s;
  // leaving — the best path from s round to any candidate of position 0, computed as the same
  // pass flown backwards (a Dubins path reversed is one between the headings turned by π, of the
  // same length). Each misses the cost the fixed start adds at its own end, so their maximum is
  // close for the starts that compete.
  const Sweep free = sweep(cand, {std::vector<double>(c0, 0.0)}, rho);
  std::vector<double> bound(c0, kInf);
  for (std::size_t s = 0; s < c0; ++s)
    for (std::size_t j = 0; j < cn; ++j)
      bound[s] = std::min(bound[s], free.last[j] + dubins_length(cand[n - 1].pose[j], cand[0].pose[s], rho));
  // The free pass's paths, each closed back to its own start, are loops too: a first incumbent
  // usually within metres of the optimum, so that few starts have a bound below it.
  for (std::size_t j = 0; j < cn; ++j) {
    std::vector<std::size_t> idx = back_track(free, cand, 0, j);
    const double loop = free.last[j] + dubins_length(cand[n - 1].pose[j], cand[0].pose[idx[0]], rho);
    if (loop < incumbent.length_m) incumbent = {loop, std::move(idx)};
  }
  Candidates back;
  back.reserve(n);
  auto flipped = [](Level l) {
    for (Pose2& p : l.pose) p.theta += M_PI;
    for (Vec2& u : l.unit) u = -u;
    return l;
  };
  back.push_back(flipped(cand[0]));
  for (std::size_t k = n - 1; k > 0; --k) back.push_back(flipped(cand[k]));
  const Level start_back = flipped(cand[0]);
  const Sweep leave = sweep(back, {std::vector<double>(c0, 0.0)}, rho);
  const std::size_t c1 = back[n - 1].pose.size();
  for (std::size_t s = 0; s < c0; ++s) {
    double b = kInf;
    for (std::size_t j = 0; j < c1; ++j)
      b = std::min(b, leave.last[j] + dubins_length(back[n - 1].pose[j], start_back.pose[s], rho));
    // Rounding may put the reversed length a few ulps above the forward one: keep it a bound.
    bound[s] = std::max(bound[s], b - slack(b));
  }
  std::vector<std::size_t> pending(c0);
  std::iota(pending.begin(), pending.end(), 0);
  std::stable_sort(pending.begin(), pending.end(), [&](std::size_t a, std::size_t b) { return bound[a] < bound[b]; });
  std::size_t next = 0;
  for (int sweeps = 0;; ++sweeps) {
    std::vector<std::size_t> batch;
    for (; next < pending.size() && batch.size() < kStartsPerSweep && bound[pending[next]] < incumbent.length_m; ++next)
      batch.push_back(pending[next]);
    if (batch.empty()) {
      exact = true;
      return incumbent;
    }
    if (sweeps == kMaxStartSweeps) {
      exact = false;
      return incumbent;
    }
    Choice c = best_loop(cand, batch, rho);
    if (c.length_m < incumbent.length_m) incumbent = std::move(c);
  }
}

}  // namespace

double dubins_tour_length(const std::vector<Vec2>& pts, const HeadedTour& t, double rho, bool closed) {
  const std::size_t n = t.order.size();
  double len = 0.0;
  for (std::size_t k = 0; k + 1 < n || (closed && k < n); ++k) {
    const std::size_t m = (k + 1) % n;
    len += dubins_length(pose(pts[t.order[k]], t.theta[k]), pose(pts[t.order[m]], t.theta[m]), rho);
  }
  return len;
}

double dubins_tour_length(const NeighbourhoodTour& t, double rho, bool closed) {
  const std::size_t n = t.poses.size();
  double len = 0.0;
  for (std::size_t k = 0; k + 1 < n || (closed && k < n); ++k) len += dubins_length(t.poses[k], t.poses[(k + 1) % n], rho);
  return len;
}

HeadedTour alternating_headings(const std::vector<Vec2>& pts, const std::vector<std::size_t>& order, double rho, bool closed) {
  check(pts, order, rho);
  const std::size_t n = order.size();
  HeadedTour t;
  t.order = order;
  t.theta.resize(n);
  for (std::size_t k = 0; k < n; k += 2) {
    if (k + 1 < n) {
      const double d = direction(pts[order[k]], pts[order[k + 1]]);
      t.theta[k] = t.theta[k + 1] = d;
    } else {
      // The last of an odd count: towards its successor (the first point), or along the
      // incoming leg when the tour is open.
      t.theta[k] = closed ? direction(pts[order[k]], pts[order[0]]) : direction(pts[order[k - 1]], pts[order[k]]);
    }
  }
  t.length_m = dubins_tour_length(pts, t, rho, closed);
  return t;
}

HeadedTour dp_headings(const std::vector<Vec2>& pts, const std::vector<std::size_t>& order, double rho, int headings, bool closed,
                       const Budget& budget) {
  check(pts, order, rho);
  if (headings < 1) throw_usage_error("`headings` must be at least 1");
  const Candidates cand = candidates(pts, order, headings, 0.0, 0, closed, budget);
  Choice best;
  try {
    if (closed) {
      // Exact: every start heading in one sweep, the closing leg returning to it.
      std::vector<std::size_t> all(cand[0].pose.size());
      std::iota(all.begin(), all.end(), 0);
      best = best_loop(cand, all, rho);
    } else {
      best = best_open(cand, rho);
    }
  } catch (const SweepStopped&) {
    // Past the budget: the alternating headings on the same order, a tour in O(n), counted as
    // a stop so that the result says stopped_at_budget.
    (void)budget.spent();
    return alternating_headings(pts, order, rho, closed);
  }
  HeadedTour t;
  t.order = order;
  t.length_m = best.length_m;
  for (std::size_t k = 0; k < order.size(); ++k) t.theta.push_back(cand[k].pose[best.index[k]].theta);
  return t;
}

NeighbourhoodTour dp_neighbourhoods(const std::vector<Vec2>& pts, const std::vector<std::size_t>& order, double rho, int headings,
                                    double delta, int boundary_samples, bool closed, const Budget& budget) {
  if (!(delta >= 0.0) || !std::isfinite(delta)) throw_usage_error("`delta` must be ≥ 0 metres");
  if (delta > 0.0 && boundary_samples < 1) throw_usage_error("`boundary_samples` must be at least 1");
  const HeadedTour base = dp_headings(pts, order, rho, headings, closed, budget);
  NeighbourhoodTour t;
  t.order = order;
  t.length_m = base.length_m;
  for (std::size_t k = 0; k < order.size(); ++k) t.poses.push_back(pose(pts[order[k]], base.theta[k]));
  if (delta == 0.0) return t;

  const Candidates cand = candidates(pts, order, headings, delta, boundary_samples, closed, budget);
  // dp_headings' tour as candidate indices: the waypoint's own headings come first in cand[k],
  // in dp_headings' order, so the first equal heading is the one it chose.
  Choice incumbent{base.length_m, {}};
  for (std::size_t k = 0; k < order.size(); ++k) {
    std::size_t i = 0;
    while (cand[k].pose[i].theta != base.theta[k]) ++i;
    incumbent.index.push_back(i);
  }
  Choice best;
  try {
    if (closed) {
      best = search_loop(cand, rho, std::move(incumbent), t.exact);
    } else {
      best = best_open(cand, rho);  // over a superset of dp_headings' candidates: never longer
    }
  } catch (const SweepStopped&) {
    (void)budget.spent();  // past the budget: dp_headings' tour, a stop
    t.exact = false;
    return t;
  }
  if (!(best.length_m < t.length_m)) return t;
  t.length_m = best.length_m;
  for (std::size_t k = 0; k < order.size(); ++k) t.poses[k] = cand[k].pose[best.index[k]];
  return t;
}

}  // namespace vantage::plan::tour
