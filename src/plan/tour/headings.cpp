#include "vantage/plan/tour/headings.hpp"

#include <cmath>
#include <limits>

#include "vantage/core/error.hpp"

namespace vantage::plan::tour {

namespace {

void check(const std::vector<Vec2>& points, const std::vector<std::size_t>& order, double rho) {
  if (!(rho > 0.0) || !std::isfinite(rho)) throw_usage_error("--turn-radius must be a positive number of metres");
  if (order.size() < 2) throw_usage_error("a tour needs at least two waypoints");
  for (std::size_t k : order)
    if (k >= points.size()) throw Error(ErrorCategory::kInternal, "tour order names a point that does not exist");
}

double direction(const Vec2& a, const Vec2& b) { return std::atan2(b.y() - a.y(), b.x() - a.x()); }

Pose2 pose(const Vec2& p, double theta) { return {p.x(), p.y(), theta}; }

// Candidate headings of position k of the order: the uniform grid, then the directions of its
// outgoing and incoming legs (which is where the alternating algorithm puts them).
std::vector<double> candidates(const std::vector<Vec2>& pts, const std::vector<std::size_t>& order, std::size_t k,
                               int headings, bool closed) {
  const std::size_t n = order.size();
  std::vector<double> c;
  for (int h = 0; h < headings; ++h) c.push_back(2.0 * M_PI * h / headings);
  const Vec2& p = pts[order[k]];
  if (k + 1 < n || closed) c.push_back(direction(p, pts[order[(k + 1) % n]]));
  if (k > 0 || closed) c.push_back(direction(pts[order[(k + n - 1) % n]], p));
  return c;
}

// Dubins length of every (heading at k−1, heading at k) pair of every leg, k = 1..n−1. The
// closed DP runs once per start heading over the same legs, so they are computed once here.
using LegCosts = std::vector<std::vector<double>>;  // [k][i · |cand[k]| + j]

LegCosts leg_costs(const std::vector<Vec2>& pts, const std::vector<std::size_t>& order,
                   const std::vector<std::vector<double>>& cand, double rho) {
  const std::size_t n = order.size();
  LegCosts costs(n);
  for (std::size_t k = 1; k < n; ++k) {
    const Vec2& a = pts[order[k - 1]];
    const Vec2& b = pts[order[k]];
    const std::size_t cj = cand[k].size();
    costs[k].resize(cand[k - 1].size() * cj);
    for (std::size_t i = 0; i < cand[k - 1].size(); ++i)
      for (std::size_t j = 0; j < cj; ++j)
        costs[k][i * cj + j] = dubins_length(pose(a, cand[k - 1][i]), pose(b, cand[k][j]), rho);
  }
  return costs;
}

// Forward DP from a fixed set of start costs at position 0: the best cost of each candidate at
// every position and the back pointers.
struct Forward {
  std::vector<std::vector<double>> cost;
  std::vector<std::vector<int>> from;
};

Forward forward(const std::vector<std::vector<double>>& cand, const LegCosts& legs, const std::vector<double>& start_cost) {
  const std::size_t n = cand.size();
  Forward f;
  f.cost.resize(n);
  f.from.resize(n);
  f.cost[0] = start_cost;
  f.from[0].assign(start_cost.size(), -1);
  for (std::size_t k = 1; k < n; ++k) {
    const std::size_t cj = cand[k].size();
    f.cost[k].assign(cj, std::numeric_limits<double>::infinity());
    f.from[k].assign(cj, -1);
    for (std::size_t i = 0; i < cand[k - 1].size(); ++i) {
      if (!std::isfinite(f.cost[k - 1][i])) continue;
      for (std::size_t j = 0; j < cj; ++j) {
        const double c = f.cost[k - 1][i] + legs[k][i * cj + j];
        if (c < f.cost[k][j]) f.cost[k][j] = c, f.from[k][j] = static_cast<int>(i);
      }
    }
  }
  return f;
}

std::vector<double> back_track(const Forward& f, const std::vector<std::vector<double>>& cand, int last) {
  const std::size_t n = cand.size();
  std::vector<double> theta(n);
  int j = last;
  for (std::size_t k = n; k-- > 0;) {
    theta[k] = cand[k][static_cast<std::size_t>(j)];
    j = f.from[k][static_cast<std::size_t>(j)];
  }
  return theta;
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

HeadedTour alternating_headings(const std::vector<Vec2>& pts, const std::vector<std::size_t>& order, double rho,
                                bool closed) {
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

HeadedTour dp_headings(const std::vector<Vec2>& pts, const std::vector<std::size_t>& order, double rho, int headings,
                       bool closed) {
  check(pts, order, rho);
  if (headings < 1) throw_usage_error("--headings must be at least 1");
  const std::size_t n = order.size();
  std::vector<std::vector<double>> cand(n);
  for (std::size_t k = 0; k < n; ++k) cand[k] = candidates(pts, order, k, headings, closed);
  HeadedTour best;
  best.order = order;
  best.length_m = std::numeric_limits<double>::infinity();
  const LegCosts legs = leg_costs(pts, order, cand, rho);
  const std::size_t starts = closed ? cand[0].size() : 1;
  for (std::size_t s = 0; s < starts; ++s) {
    // Closed: the start heading is fixed to candidate s and the closing leg returns to it.
    std::vector<double> start(cand[0].size(), closed ? std::numeric_limits<double>::infinity() : 0.0);
    if (closed) start[s] = 0.0;
    const Forward f = forward(cand, legs, start);
    for (std::size_t j = 0; j < cand[n - 1].size(); ++j) {
      double c = f.cost[n - 1][j];
      if (closed)
        c += dubins_length(pose(pts[order[n - 1]], cand[n - 1][j]), pose(pts[order[0]], cand[0][s]), rho);
      if (c < best.length_m) {
        best.length_m = c;
        best.theta = back_track(f, cand, static_cast<int>(j));
      }
    }
  }
  return best;
}

}  // namespace vantage::plan::tour
