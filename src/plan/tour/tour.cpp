#include "vantage/plan/tour/tour.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

#include "vantage/core/error.hpp"

namespace vantage::plan::tour {

namespace {

constexpr double kEmptyPieceM = 1e-6;

// One piece of the flown path: the word's segments of every leg, empty ones dropped.
struct Piece {
  SegmentKind kind;
  double length_m;
};

std::vector<Piece> pieces(const Tour& t) {
  std::vector<Piece> out;
  for (const DubinsPath& leg : t.legs) {
    const auto kinds = segment_kinds(leg.word);
    for (int s = 0; s < 3; ++s)
      if (leg.segment_m[s] > kEmptyPieceM) out.push_back({kinds[s], leg.segment_m[s]});
  }
  return out;
}

}  // namespace

double Tour::length_m() const {
  double s = 0.0;
  for (const DubinsPath& leg : legs) s += leg.length();
  return s;
}

Tour make_tour(std::string method, std::vector<std::size_t> order, std::vector<Pose2> poses, double rho, bool closed) {
  if (order.size() != poses.size() || order.size() < 2)
    throw Error(ErrorCategory::kInternal, "tour: order and poses differ in size or have fewer than two waypoints");
  Tour t;
  t.method = std::move(method);
  t.turn_radius_m = rho;
  t.closed = closed;
  t.order = std::move(order);
  t.poses = std::move(poses);
  const std::size_t n = t.order.size();
  for (std::size_t k = 0; k + 1 < n || (closed && k < n); ++k)
    t.legs.push_back(shortest_dubins_path(t.poses[k], t.poses[(k + 1) % n], rho));
  return t;
}

Tour make_tour(std::string method, const std::vector<Vec2>& points, const HeadedTour& h, double rho, bool closed) {
  if (h.theta.size() != h.order.size()) throw Error(ErrorCategory::kInternal, "tour: headings and order differ in size");
  std::vector<Pose2> poses;
  for (std::size_t k = 0; k < h.order.size(); ++k) {
    const Vec2& p = points.at(h.order[k]);
    poses.push_back({p.x(), p.y(), h.theta[k]});
  }
  return make_tour(std::move(method), h.order, std::move(poses), rho, closed);
}

TourMetrics tour_metrics(const Tour& t, double speed) {
  if (!(speed > 0.0) || !std::isfinite(speed)) throw_usage_error("`speed` must be a positive number of m/s");
  TourMetrics m;
  const std::vector<Piece> ps = pieces(t);
  for (const Piece& p : ps) (p.kind == SegmentKind::kStraight ? m.straight_m : m.arc_m) += p.length_m;
  m.length_m = m.straight_m + m.arc_m;
  m.flight_time_s = m.length_m / speed;
  // Turns: runs of same-direction arcs. A closed loop's run may wrap from the last piece to the
  // first, so the walk starts after a break (a straight piece or a change of direction).
  const std::size_t n = ps.size();
  std::size_t start = 0;
  bool has_break = false;
  for (std::size_t k = 0; k < n && t.closed; ++k) {
    const Piece& prev = ps[(k + n - 1) % n];
    if (ps[k].kind == SegmentKind::kStraight || prev.kind != ps[k].kind) {
      start = k;
      has_break = true;
      break;
    }
  }
  if (t.closed && !has_break && n > 0) {  // one endless turn: a circle
    m.turns = 1;
    m.sharp_turns = m.arc_m / t.turn_radius_m > kSharpTurnRad ? 1 : 0;
    return m;
  }
  double run = 0.0;
  SegmentKind run_kind = SegmentKind::kStraight;
  auto close_run = [&] {
    if (run_kind != SegmentKind::kStraight && run > 0.0) {
      ++m.turns;
      if (run / t.turn_radius_m > kSharpTurnRad) ++m.sharp_turns;
    }
    run = 0.0;
  };
  for (std::size_t i = 0; i < n; ++i) {
    const Piece& p = ps[(start + i) % n];
    if (p.kind != run_kind) close_run();
    run_kind = p.kind;
    if (p.kind != SegmentKind::kStraight) run += p.length_m;
  }
  close_run();
  return m;
}

std::vector<PathPoint> densify(const Tour& t, const std::vector<double>& z, double step, std::size_t max_points) {
  if (!(step > 0.0) || !std::isfinite(step)) throw_usage_error("`step` must be a positive number of metres");
  const double total = t.length_m();
  if (total / step + 2.0 * double(t.legs.size()) + 2.0 > double(max_points))
    throw_usage_error("`step` " + std::to_string(step) + " m would densify the " + std::to_string(total) +
                      " m tour into more than " + std::to_string(max_points) + " points");
  const std::size_t n = t.order.size();
  std::vector<PathPoint> out;
  double s0 = 0.0;
  for (std::size_t k = 0; k < t.legs.size(); ++k) {
    const DubinsPath& leg = t.legs[k];
    const double za = z.at(t.order[k]);
    const double zb = z.at(t.order[(k + 1) % n]);
    const double len = leg.length();
    for (const DubinsSample& d : leg.sample(step)) {
      if (k > 0 && d.s == 0.0) continue;  // the previous leg's end
      const double f = len > 0.0 ? d.s / len : 1.0;
      PathPoint p;
      p.s = s0 + d.s;
      p.position = Vec3(d.pose.x, d.pose.y, za + f * (zb - za));
      p.theta = d.pose.theta;
      p.on_arc = d.on_arc();
      p.leg = k;
      out.push_back(p);
    }
    s0 += len;
  }
  return out;
}

std::vector<PathPoint> flyable_points(const Tour& t, const std::vector<double>& z, double arc_step_deg) {
  if (!(arc_step_deg > 0.0)) throw Error(ErrorCategory::kInternal, "flyable_points: arc step must be positive");
  const std::size_t n = t.order.size();
  std::vector<PathPoint> out;
  double s0 = 0.0;
  auto add = [&](const DubinsPath& leg, std::size_t k, double s, bool arc) {
    const double za = z.at(t.order[k]), zb = z.at(t.order[(k + 1) % n]);
    const double len = leg.length();
    const Pose2 q = leg.point_at(s);
    PathPoint p;
    p.s = s0 + s;
    p.position = Vec3(q.x, q.y, za + (len > 0.0 ? s / len : 1.0) * (zb - za));
    p.theta = q.theta;
    p.on_arc = arc;
    p.leg = k;
    out.push_back(p);
  };
  const double step_m = t.turn_radius_m * arc_step_deg * M_PI / 180.0;
  for (std::size_t k = 0; k < t.legs.size(); ++k) {
    const DubinsPath& leg = t.legs[k];
    if (k == 0) add(leg, 0, 0.0, false);
    const auto kinds = segment_kinds(leg.word);
    double s = 0.0;
    for (int g = 0; g < 3; ++g) {
      const double len = leg.segment_m[g];
      if (len <= kEmptyPieceM) continue;
      const bool arc = kinds[g] != SegmentKind::kStraight;
      const int parts = arc ? std::max(1, int(std::ceil(len / step_m - 1e-9))) : 1;
      for (int i = 1; i <= parts; ++i) add(leg, k, s + len * i / parts, arc);
      s += len;
    }
    if (out.back().leg != k || leg.length() <= kEmptyPieceM) add(leg, k, leg.length(), false);
    s0 += leg.length();
  }
  return out;
}

double compass_deg(double theta) {
  double d = 90.0 - theta * 180.0 / M_PI;
  d = std::fmod(d, 360.0);
  if (d < 0.0) d += 360.0;
  if (d >= 360.0) d -= 360.0;
  return d;
}

}  // namespace vantage::plan::tour
