#include "vantage/plan/trajectory/lio.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <nlopt.hpp>
#include <string>

#include "vantage/core/error.hpp"

namespace vantage::plan::trajectory {

namespace {

// The bounds of the brief's LIO: climb within ±60°, tangent lengths in [0.05,
// 1] × the chord (longer tangents make loops and cusps, shorter ones a corner
// flown at walking pace).
constexpr double kMaxClimb = M_PI / 3.0;
constexpr double kMinLengthShare = 0.05;
constexpr double kMaxLengthShare = 1.0;
constexpr double kInitialShare = 1.0 / 3.0;
// BOBYQA's first trust region: a fraction of each variable's range, wide enough
// to leave the starting tangent, small enough to stay in the same basin.
constexpr double kStepTheta = 0.25;  // rad
constexpr double kStepPsi = 0.15;    // rad
constexpr double kStepLengthShare = 0.15;
// A change counts only when it saves more than this share of the window's time:
// below, it is the quadrature's noise, and accepting it would make LIO wander.
constexpr double kMinGainShare = 1e-9;

/// A unit vector perpendicular to u, horizontal when u is not vertical.
Vec3 perpendicular(const Vec3& u) {
  const Vec3 h(-u.y(), u.x(), 0.0);
  return h.norm() > 1e-12 * u.norm() ? Vec3(h.normalized()) : Vec3::UnitX();
}

void set_direction(Joint& j, const Vec3& dir) {
  j.theta = std::atan2(dir.y(), dir.x());
  j.psi = std::clamp(std::atan2(dir.z(), std::hypot(dir.x(), dir.y())), -kMaxClimb, kMaxClimb);
}

}  // namespace

void LioParams::validate() const {
  if (sweeps < 0) throw_usage_error("LIO sweeps must not be negative");
  if (max_evaluations_per_joint < 1) throw_usage_error("LIO needs at least 1 evaluation per joint");
  if (!(ds_m > 0.0) || !std::isfinite(ds_m)) throw_usage_error("the LIO sampling step must be positive");
  if (window < 1) throw_usage_error("LIO optimises at least 1 joint at a time");
}

BezierChain initial_chain(const std::vector<Vec3>& visits, bool closed) {
  BezierChain chain;
  chain.closed = closed;
  const std::size_t n = visits.size();
  for (std::size_t i = 0; i < n; ++i)
    if (!visits[i].allFinite())
      throw Error(ErrorCategory::kInput, "visit " + std::to_string(i + 1) + " has a non-finite coordinate");
  chain.joints.resize(n);
  for (std::size_t i = 0; i < n; ++i) chain.joints[i].p = visits[i];
  if (n < 2) return chain;
  for (std::size_t i = 0; i < n; ++i) {
    Joint& j = chain.joints[i];
    const bool has_prev = closed || i > 0, has_next = closed || i + 1 < n;
    const Vec3 in = has_prev ? Vec3(visits[i] - visits[(i + n - 1) % n]) : Vec3::Zero();
    const Vec3 out = has_next ? Vec3(visits[(i + 1) % n] - visits[i]) : Vec3::Zero();
    Vec3 dir = Vec3::Zero();
    if (in.norm() > 0.0) dir += in.normalized();
    if (out.norm() > 0.0) dir += out.normalized();
    // A reversal (the chords cancel, e.g. a closed loop of 2): turn across the
    // chord.
    if (dir.norm() < 1e-9) dir = perpendicular(out.norm() > 0.0 ? out : (in.norm() > 0.0 ? in : Vec3::UnitX()));
    set_direction(j, dir.normalized());
    j.l_in = kInitialShare * (has_prev ? in.norm() : out.norm());
    j.l_out = kInitialShare * (has_next ? out.norm() : in.norm());
  }
  return chain;
}

BezierChain optimise_chain(BezierChain chain, const VehicleLimits& limits, bool periodic, const LioParams& params) {
  limits.validate();
  params.validate();
  const std::size_t nc = chain.curves();
  const std::size_t nj = chain.joints.size();
  if (nc == 0 || params.sweeps == 0) return chain;
  double total = 0.0;
  std::vector<double> speeds = joint_speeds(chain, limits, periodic, params.ds_m, &total);
  const auto chord = [&](std::size_t k) { return (chain.joints[chain.end_joint(k)].p - chain.joints[k].p).norm(); };

  // Joints optimised together: a closed chain keeps at least one joint fixed, so that the
  // window of curves they shape (block + 1) is never the whole loop twice.
  const std::size_t block =
      std::min<std::size_t>(std::size_t(params.window), chain.closed ? std::max<std::size_t>(nj - 1, 1) : nj);
  for (int sweep = 0; sweep < params.sweeps; ++sweep) {
    for (std::size_t i = 0; i < nj; ++i) {
      // The joints of the block (consecutive, modulo nj when closed; an open chain's block
      // stops at its last joint) and the curves they shape: from the first joint's incoming
      // curve to the last joint's outgoing one.
      std::vector<std::size_t> joints;
      for (std::size_t b = 0; b < block; ++b) {
        if (!chain.closed && i + b >= nj) break;
        joints.push_back((i + b) % nj);
      }
      const std::size_t last = joints.back();
      const bool has_in = chain.closed || i > 0;
      const bool has_out = chain.closed || last + 1 < nj;
      const std::size_t first = has_in ? (i + nc - 1) % nc : i;
      const std::size_t count = (has_in ? 1 : 0) + (joints.size() - 1) + (has_out ? 1 : 0);
      if (count == 0) continue;
      const std::size_t last_curve = (first + count - 1) % nc;
      const double v_start = speeds[first], v_end = speeds[chain.end_joint(last_curve)];

      // The variables, per joint: θ, ψ, and the tangent lengths of the curves that exist.
      std::vector<Joint> original;
      std::vector<double> x, lo, hi, step;
      struct Slots {
        std::size_t theta = 0;
        int l_in = -1, l_out = -1;
      };
      std::vector<Slots> slots;
      for (std::size_t j : joints) {
        const Joint& o = chain.joints[j];
        original.push_back(o);
        Slots sl;
        sl.theta = x.size();
        x.push_back(o.theta), lo.push_back(o.theta - M_PI), hi.push_back(o.theta + M_PI), step.push_back(kStepTheta);
        x.push_back(std::clamp(o.psi, -kMaxClimb, kMaxClimb)), lo.push_back(-kMaxClimb), hi.push_back(kMaxClimb),
            step.push_back(kStepPsi);
        const auto add_length = [&](double value, double chord_m, int& where) {
          if (!(chord_m > 0.0)) return;
          where = static_cast<int>(x.size());
          lo.push_back(kMinLengthShare * chord_m);
          hi.push_back(kMaxLengthShare * chord_m);
          x.push_back(std::clamp(value, lo.back(), hi.back()));
          step.push_back(kStepLengthShare * chord_m);
        };
        if (chain.closed || j > 0) add_length(o.l_in, chord((j + nc - 1) % nc), sl.l_in);
        if (chain.closed || j + 1 < nj) add_length(o.l_out, chord(j), sl.l_out);
        slots.push_back(sl);
      }
      const auto apply = [&](const double* v) {
        for (std::size_t b = 0; b < joints.size(); ++b) {
          Joint& j = chain.joints[joints[b]];
          j.theta = v[slots[b].theta];
          j.psi = v[slots[b].theta + 1];
          if (slots[b].l_in >= 0) j.l_in = v[slots[b].l_in];
          if (slots[b].l_out >= 0) j.l_out = v[slots[b].l_out];
        }
      };
      const auto restore = [&] {
        for (std::size_t b = 0; b < joints.size(); ++b) chain.joints[joints[b]] = original[b];
      };
      struct Best {
        double f = std::numeric_limits<double>::infinity();
        std::vector<double> x;
      } best;
      auto window = [&](const double* v) {
        apply(v);
        const double f = window_time(chain, limits, first, count, v_start, v_end, params.ds_m);
        if (f < best.f) best.f = f, best.x.assign(v, v + x.size());
        return f;
      };
      restore();
      const double before = window_time(chain, limits, first, count, v_start, v_end, params.ds_m);
      window(x.data());  // the start, clamped into the bounds

      nlopt::opt opt(nlopt::LN_BOBYQA, static_cast<unsigned>(x.size()));
      opt.set_lower_bounds(lo);
      opt.set_upper_bounds(hi);
      opt.set_initial_step(step);
      opt.set_maxeval(params.max_evaluations_per_joint * static_cast<int>(joints.size()));
      opt.set_xtol_rel(1e-6);
      using Fn = decltype(window);
      opt.set_min_objective([](unsigned, const double* v, double*, void* data) { return (*static_cast<Fn*>(data))(v); },
                            static_cast<void*>(&window));
      std::vector<double> xs = x;
      double fmin = 0.0;
      try {
        opt.optimize(xs, fmin);
      } catch (const std::exception&) {
        // NLopt gives up on rounding or a tiny trust region; the best point
        // seen is still good.
      }
      restore();
      if (!(best.f < before - kMinGainShare * before)) continue;
      apply(best.x.data());
      // Keep the change only if the whole chain is not slower: moving the joints
      // also changes what the neighbouring curves may do at their far ends.
      double t = 0.0;
      std::vector<double> s = joint_speeds(chain, limits, periodic, params.ds_m, &t);
      if (t <= total) {
        total = t;
        speeds.swap(s);
      } else {
        restore();
      }
    }
  }
  return chain;
}

}  // namespace vantage::plan::trajectory
