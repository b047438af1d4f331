#include "vantage/plan/tour/dubins.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "vantage/core/error.hpp"

namespace vantage::plan::tour {

namespace {

constexpr double kTwoPi = 2.0 * M_PI;
// An angle this close below 2π (or this far below 0) is a zero that rounding moved across the
// wrap: the straight-ahead pair gives α = 2π − 1 ulp. 1e-9 rad costs ρ·1e-9 in the end point.
constexpr double kAngleSnap = 1e-9;
// A squared straight length this far below zero is a tangent of length zero (circles touching).
constexpr double kSquareSnap = -1e-10;

double mod2pi(double a) {
  double m = a - kTwoPi * std::floor(a / kTwoPi);
  if (m >= kTwoPi - kAngleSnap || m < 0.0) m = 0.0;
  return m;
}

// Segment lengths of one word in units of ρ; `ok` false when the word has no solution.
struct Word {
  double t = 0, p = 0, q = 0;
  bool ok = false;
  double total() const { return t + p + q; }
};

// The closed forms in the frame where the start is at the origin, the goal at (d, 0) (d in units
// of ρ) and the headings are α and β. With sa = sin α … they follow from putting the two circle
// centres at the start ± (−sin, cos) and the goal likewise, and joining them by a tangent (CSC)
// or by a third circle touching both (CCC).
struct Frame {
  double d, sa, ca, sb, cb, cab;  // cab = cos(α − β)
  double alpha, beta;
};

Word lsl(const Frame& f) {
  const double p2 = 2.0 + f.d * f.d - 2.0 * f.cab + 2.0 * f.d * (f.sa - f.sb);
  if (p2 < kSquareSnap) return {};
  const double phi = std::atan2(f.cb - f.ca, f.d + f.sa - f.sb);
  return {mod2pi(phi - f.alpha), std::sqrt(std::max(p2, 0.0)), mod2pi(f.beta - phi), true};
}

Word rsr(const Frame& f) {
  const double p2 = 2.0 + f.d * f.d - 2.0 * f.cab + 2.0 * f.d * (f.sb - f.sa);
  if (p2 < kSquareSnap) return {};
  const double phi = std::atan2(f.ca - f.cb, f.d - f.sa + f.sb);
  return {mod2pi(f.alpha - phi), std::sqrt(std::max(p2, 0.0)), mod2pi(phi - f.beta), true};
}

Word lsr(const Frame& f) {
  const double p2 = -2.0 + f.d * f.d + 2.0 * f.cab + 2.0 * f.d * (f.sa + f.sb);
  if (p2 < kSquareSnap) return {};
  const double p = std::sqrt(std::max(p2, 0.0));
  const double phi = std::atan2(-f.ca - f.cb, f.d + f.sa + f.sb) - std::atan2(-2.0, p);
  return {mod2pi(phi - f.alpha), p, mod2pi(phi - f.beta), true};
}

Word rsl(const Frame& f) {
  const double p2 = -2.0 + f.d * f.d + 2.0 * f.cab - 2.0 * f.d * (f.sa + f.sb);
  if (p2 < kSquareSnap) return {};
  const double p = std::sqrt(std::max(p2, 0.0));
  const double phi = std::atan2(f.ca + f.cb, f.d - f.sa - f.sb) - std::atan2(2.0, p);
  return {mod2pi(f.alpha - phi), p, mod2pi(f.beta - phi), true};
}

// CCC: the middle circle's arc is the longer of the two solutions (p > π); the shorter one is
// never optimal (Dubins 1957, and Bui et al. 1994 on the CCC case).
Word rlr(const Frame& f) {
  const double c = (6.0 - f.d * f.d + 2.0 * f.cab + 2.0 * f.d * (f.sa - f.sb)) / 8.0;
  if (std::abs(c) > 1.0) return {};
  const double p = mod2pi(kTwoPi - std::acos(c));
  const double t = mod2pi(f.alpha - std::atan2(f.ca - f.cb, f.d - f.sa + f.sb) + 0.5 * p);
  return {t, p, mod2pi(f.alpha - f.beta - t + p), true};
}

Word lrl(const Frame& f) {
  const double c = (6.0 - f.d * f.d + 2.0 * f.cab + 2.0 * f.d * (f.sb - f.sa)) / 8.0;
  if (std::abs(c) > 1.0) return {};
  const double p = mod2pi(kTwoPi - std::acos(c));
  const double t = mod2pi(-f.alpha + std::atan2(-f.ca + f.cb, f.d + f.sa - f.sb) + 0.5 * p);
  return {t, p, mod2pi(f.beta - f.alpha - t + p), true};
}

void check_radius(double rho) {
  if (!(rho > 0.0) || !std::isfinite(rho))
    throw Error(ErrorCategory::kUsage, "Dubins path: the turning radius must be positive and finite, got " + std::to_string(rho));
}

// The best word and its normalised lengths; no allocation.
Word best_word(const Pose2& from, const Pose2& to, double rho, DubinsWord& word) {
  const double dx = to.x - from.x, dy = to.y - from.y;
  const double d = std::hypot(dx, dy) / rho;
  // The frame's x axis is the line from start to goal; with coincident points any axis will do.
  const double th = d > 0.0 ? std::atan2(dy, dx) : 0.0;
  Frame f;
  f.d = d;
  f.alpha = mod2pi(from.theta - th);
  f.beta = mod2pi(to.theta - th);
  f.sa = std::sin(f.alpha);
  f.ca = std::cos(f.alpha);
  f.sb = std::sin(f.beta);
  f.cb = std::cos(f.beta);
  f.cab = std::cos(f.alpha - f.beta);
  const Word words[6] = {lsl(f), lsr(f), rsl(f), rsr(f), rlr(f), lrl(f)};
  Word best;
  best.t = std::numeric_limits<double>::infinity();
  int k_best = 0;
  for (int k = 0; k < 6; ++k)
    if (words[k].ok && words[k].total() < best.total()) best = words[k], k_best = k;
  word = static_cast<DubinsWord>(k_best);
  return best;
}

// Advances a pose along one segment of length `len` metres.
Pose2 advance(const Pose2& a, SegmentKind kind, double len, double rho) {
  Pose2 b = a;
  switch (kind) {
    case SegmentKind::kStraight:
      b.x += len * std::cos(a.theta);
      b.y += len * std::sin(a.theta);
      break;
    case SegmentKind::kLeft:  // centre at a + ρ(−sin θ, cos θ)
      b.theta = a.theta + len / rho;
      b.x += rho * (std::sin(b.theta) - std::sin(a.theta));
      b.y -= rho * (std::cos(b.theta) - std::cos(a.theta));
      break;
    case SegmentKind::kRight:  // centre at a + ρ(sin θ, −cos θ)
      b.theta = a.theta - len / rho;
      b.x -= rho * (std::sin(b.theta) - std::sin(a.theta));
      b.y += rho * (std::cos(b.theta) - std::cos(a.theta));
      break;
  }
  return b;
}

double wrap_heading(double a) {
  const double m = a - kTwoPi * std::floor(a / kTwoPi);
  return m >= kTwoPi ? 0.0 : m;
}

}  // namespace

const char* to_string(DubinsWord word) {
  switch (word) {
    case DubinsWord::kLSL: return "LSL";
    case DubinsWord::kLSR: return "LSR";
    case DubinsWord::kRSL: return "RSL";
    case DubinsWord::kRSR: return "RSR";
    case DubinsWord::kRLR: return "RLR";
    case DubinsWord::kLRL: return "LRL";
  }
  return "?";
}

std::array<SegmentKind, 3> segment_kinds(DubinsWord word) {
  constexpr auto L = SegmentKind::kLeft, S = SegmentKind::kStraight, R = SegmentKind::kRight;
  switch (word) {
    case DubinsWord::kLSL: return {L, S, L};
    case DubinsWord::kLSR: return {L, S, R};
    case DubinsWord::kRSL: return {R, S, L};
    case DubinsWord::kRSR: return {R, S, R};
    case DubinsWord::kRLR: return {R, L, R};
    case DubinsWord::kLRL: return {L, R, L};
  }
  return {S, S, S};
}

double dubins_length(const Pose2& from, const Pose2& to, double turn_radius_m) {
  check_radius(turn_radius_m);
  DubinsWord word;
  return turn_radius_m * best_word(from, to, turn_radius_m, word).total();
}

DubinsPath shortest_dubins_path(const Pose2& from, const Pose2& to, double turn_radius_m) {
  check_radius(turn_radius_m);
  DubinsPath path;
  path.start = from;
  path.turn_radius_m = turn_radius_m;
  const Word w = best_word(from, to, turn_radius_m, path.word);
  path.segment_m = {turn_radius_m * w.t, turn_radius_m * w.p, turn_radius_m * w.q};
  return path;
}

Pose2 DubinsPath::point_at(double s) const {
  s = std::clamp(s, 0.0, length());
  const auto kinds = segment_kinds(word);
  Pose2 p = start;
  for (int k = 0; k < 3; ++k) {
    const double len = std::min(s, segment_m[k]);
    p = advance(p, kinds[k], len, turn_radius_m);
    s -= len;
    if (s <= 0.0) break;
  }
  p.theta = wrap_heading(p.theta);
  return p;
}

std::vector<DubinsSample> DubinsPath::sample(double step_m) const {
  if (!(step_m > 0.0) || !std::isfinite(step_m))
    throw Error(ErrorCategory::kUsage, "Dubins path: the sampling step must be positive, got " + std::to_string(step_m));
  const auto kinds = segment_kinds(word);
  const double total = length();
  std::vector<DubinsSample> out;
  out.reserve(static_cast<std::size_t>(total / step_m) + 2);
  // Each sample is advanced from the start of its segment, not from the previous sample, so the
  // error does not grow with the number of samples.
  Pose2 seg_start = start;
  double seg_s0 = 0.0;
  std::size_t i = 0;
  for (int k = 0; k < 3; ++k) {
    const double seg_end = seg_s0 + segment_m[k];
    for (double s = static_cast<double>(i) * step_m; s < seg_end; s = static_cast<double>(++i) * step_m) {
      Pose2 p = advance(seg_start, kinds[k], s - seg_s0, turn_radius_m);
      p.theta = wrap_heading(p.theta);
      out.push_back({s, p, kinds[k], k});
    }
    seg_start = advance(seg_start, kinds[k], segment_m[k], turn_radius_m);
    seg_s0 = seg_end;
  }
  // The end point: the last non-empty segment.
  int last = 2;
  while (last > 0 && segment_m[last] <= 0.0) --last;
  seg_start.theta = wrap_heading(seg_start.theta);
  out.push_back({total, seg_start, kinds[last], last});
  return out;
}

}  // namespace vantage::plan::tour
