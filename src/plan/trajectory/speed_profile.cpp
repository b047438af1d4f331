#include "vantage/plan/trajectory/speed_profile.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "vantage/core/error.hpp"

namespace vantage::plan::trajectory {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
// Below this share of the unit tangent a direction counts as absent (a vertical
// tangent has no horizontal part): the limits of that direction then bound
// nothing through s̈.
constexpr double kTinyShare = 1e-12;
// The periodic passes converge in two rounds unless rounding keeps nudging the
// speed at p₁.
constexpr int kMaxPeriodicRounds = 50;
// Pieces per curve at least, so that a very short curve still sees its
// curvature.
constexpr std::size_t kMinPieces = 4;
// What the limits promise is checked the way a user checks trajectory.csv: the
// velocity vectors of consecutive samples differenced over the piece's time.
// That difference mixes the tangential and the radial acceleration of the whole
// piece (the samples alone only see each end), and exceeded a_hor by up to
// 7.5 % on random scenes (issue 35). Pieces above kCertifiedShare of a limit
// have the speed at both ends lowered and the passes run again; the share is
// the limit itself up to rounding (a straight leg at full acceleration differs
// by exactly a_hor and keeps its analytic time; trajectory.csv writes enough
// digits for its differences to agree to 0.01 %).
constexpr double kCertifiedShare = 1.0 + 1e-9;
// Rounds of lowering and re-solving: measured, 1–4 suffice on random scenes;
// the last round lowers every offending piece to rest-speed scale (below).
constexpr int kMaxCertifyRounds = 40;

/// What the limits need of the curve at one sample: the unit tangent T = (T_h,
/// tz) and K = dT/ds = (K_h, kz), as h = |T_h|, along = K_h·T_h/h, lat = |T_h ×
/// K_h|/h, and the speed cap.
struct Geo {
  Vec3 dir = Vec3::Zero();  // unit tangent (zero at a cusp)
  double h = 1.0;
  double along = 0.0;
  double lat = 0.0;
  double tz = 0.0;
  double kz = 0.0;
  double cap = kInf;
};

Geo make_geo(const Vec3& d1, const Vec3& d2, const VehicleLimits& lim) {
  Geo g;
  const double sp = d1.norm();
  if (!(sp > 0.0)) {  // a cusp: the direction is undefined, the curve has to be
                      // flown at rest
    g.cap = 0.0;
    return g;
  }
  const Vec3 t = d1 / sp;
  g.dir = t;
  const Vec3 k = (d2 - d2.dot(t) * t) / (sp * sp);
  g.h = std::sqrt(t.x() * t.x() + t.y() * t.y());  // not std::hypot: 5x slower, no overflow risk here
  g.tz = t.z();
  g.kz = k.z();
  const double kh = std::sqrt(k.x() * k.x() + k.y() * k.y());
  if (g.h > kTinyShare) {
    g.along = (t.x() * k.x() + t.y() * k.y()) / g.h;
    g.lat = std::abs(t.x() * k.y() - t.y() * k.x()) / g.h;
    g.cap = lim.v_hor / g.h;
  } else {
    g.lat = kh;
  }
  if (std::abs(g.tz) > kTinyShare) g.cap = std::min(g.cap, lim.v_ver / std::abs(g.tz));
  // The radial acceleration v²·K leaves room for s̈ = 0 only while v²|K_h| ≤
  // a_hor and v²|K_z| ≤ a_ver: above these the vehicle cannot follow the curve
  // at all.
  if (kh > 0.0) g.cap = std::min(g.cap, std::sqrt(lim.a_hor / kh));
  if (g.kz != 0.0) g.cap = std::min(g.cap, std::sqrt(lim.a_ver / std::abs(g.kz)));
  return g;
}

/// The interval of s̈ allowed at speed v: the horizontal acceleration s̈·T_h +
/// v²K_h within the a_hor disc, the vertical s̈·tz + v²kz within ±a_ver. Returns
/// {max acceleration, max braking}, both ≥ 0 (clamped: a speed a hair above the
/// cap is kept, not reversed).
struct AccBounds {
  double acc;
  double dec;
};

AccBounds acc_bounds(const Geo& g, double v, const VehicleLimits& lim) {
  const double v2 = v * v;
  double hi = kInf;
  double lo = -kInf;
  if (g.h > kTinyShare) {
    const double lat_acc = v2 * g.lat;
    const double r = std::sqrt(std::max(0.0, lim.a_hor * lim.a_hor - lat_acc * lat_acc));
    hi = std::min(hi, (r - v2 * g.along) / g.h);
    lo = std::max(lo, (-r - v2 * g.along) / g.h);
  }
  if (std::abs(g.tz) > kTinyShare) {
    const double a = (lim.a_ver - v2 * g.kz) / g.tz;
    const double b = (-lim.a_ver - v2 * g.kz) / g.tz;
    hi = std::min(hi, std::max(a, b));
    lo = std::max(lo, std::min(a, b));
  }
  return {std::max(hi, 0.0), std::max(-lo, 0.0)};
}

/// Exact time over a piece of length L flown from v0 to v1 with
/// constant-acceleration phases: accelerate at `acc`, cruise at the highest
/// speed ≤ vc the piece allows, brake at `dec`.
double piece_time(double v0, double v1, double len, double acc, double dec, double vc) {
  if (!(len > 0.0)) return 0.0;
  const double v02 = v0 * v0, v12 = v1 * v1;
  acc = std::max(acc, (v12 - v02) / (2.0 * len));
  dec = std::max(dec, (v02 - v12) / (2.0 * len));
  const double floor2 = std::max(v02, v12);
  double vp2 = floor2;
  if (acc + dec > 0.0) vp2 = (dec * v02 + acc * v12 + 2.0 * acc * dec * len) / (acc + dec);
  vp2 = std::max(floor2, std::min(vp2, vc * vc));
  const double vp = std::sqrt(vp2);
  if (!(vp > 0.0)) return kInf;
  double xa = acc > 0.0 ? (vp2 - v02) / (2.0 * acc) : 0.0;
  double xd = dec > 0.0 ? (vp2 - v12) / (2.0 * dec) : 0.0;
  xa = std::clamp(xa, 0.0, len);
  xd = std::clamp(xd, 0.0, len - xa);
  const double xc = len - xa - xd;
  double t = 0.0;
  if (xa > 0.0) t += 2.0 * xa / (v0 + vp);
  if (xd > 0.0) t += 2.0 * xd / (vp + v1);
  if (xc > 0.0) t += xc / vp;
  return t;
}

/// The sampled window and its speeds; one per thread, reused (no allocation
/// once grown).
struct Scratch {
  std::vector<Geo> in, out;  // geometry for the piece before / after each sample
  std::vector<double> cap, ds,
      v;                           // per sample: speed cap, piece length after it, speed
  std::vector<std::size_t> joint;  // sample index of each joint of the window (count + 1)
  std::vector<std::size_t> curve;  // per sample: its curve (the outgoing one at a joint)
  std::vector<double> param;       // per sample: its Bézier parameter on `curve`
  std::vector<double> dt;          // per piece: its time (after solve)
  std::vector<Vec3> pos;           // per sample: its position
  bool keep_params = false;

  void clear() {
    in.clear(), out.clear(), cap.clear(), ds.clear(), v.clear(), joint.clear(), curve.clear(), param.clear(), dt.clear(),
        pos.clear();
  }
};

Scratch& scratch() {
  thread_local Scratch s;
  return s;
}

// 3-point Gauss–Legendre on [-1, 1]: exact for |Γ'| on straight pieces (a
// quadratic there).
constexpr double kGl3Node = 0.7745966692414834;
constexpr double kGl3Wc = 8.0 / 9.0, kGl3We = 5.0 / 9.0;

void sample_window(const BezierChain& chain, const VehicleLimits& lim, std::size_t first, std::size_t count, double ds_m,
                   Scratch& s) {
  s.clear();
  const std::size_t nc = chain.curves();
  for (std::size_t c = 0; c < count; ++c) {
    const std::size_t k = (first + c) % nc;
    const auto p = chain.control(k);
    // Power basis: Γ'(t) = b1 + 2 b2 t + 3 b3 t², Γ''(t) = 2 b2 + 6 b3 t.
    const Vec3 b1 = 3.0 * (p[1] - p[0]);
    const Vec3 b2 = 3.0 * (p[2] - 2.0 * p[1] + p[0]);
    const Vec3 b3 = p[3] - p[0] + 3.0 * (p[1] - p[2]);
    const auto d1 = [&](double t) -> Vec3 { return b1 + t * (2.0 * b2 + 3.0 * t * b3); };
    const auto d2 = [&](double t) -> Vec3 { return 2.0 * b2 + 6.0 * t * b3; };
    // The number of pieces from a cheap length estimate (the control polygon
    // bounds it above, the chord below: their mean is within a few per cent on
    // ordinary curves).
    const double est = 0.5 * ((p[1] - p[0]).norm() + (p[2] - p[1]).norm() + (p[3] - p[2]).norm() + (p[3] - p[0]).norm());
    const std::size_t n = std::max(kMinPieces, static_cast<std::size_t>(std::ceil(est / ds_m)));
    const double dt = 1.0 / static_cast<double>(n);
    for (std::size_t j = 0; j <= n; ++j) {
      const double t = j == n ? 1.0 : static_cast<double>(j) * dt;
      const Geo g = make_geo(d1(t), d2(t), lim);
      if (j == 0 && c > 0) {  // the joint with the previous curve: its sample
                              // exists already
        s.out.back() = g;
        s.cap.back() = std::min(s.cap.back(), g.cap);
        if (s.keep_params) s.curve.back() = k, s.param.back() = 0.0;
        s.joint.push_back(s.cap.size() - 1);
      } else {
        if (j == 0) s.joint.push_back(0);
        s.in.push_back(g);
        s.out.push_back(g);
        s.cap.push_back(g.cap);
        s.pos.push_back(p[0] + t * (b1 + t * (b2 + t * b3)));
        if (s.keep_params) s.curve.push_back(k), s.param.push_back(t);
      }
      if (j < n) {
        const double m = t + 0.5 * dt, h = 0.5 * dt;
        s.ds.push_back(h * (kGl3Wc * d1(m).norm() + kGl3We * (d1(m - h * kGl3Node).norm() + d1(m + h * kGl3Node).norm())));
      }
    }
  }
  s.joint.push_back(s.cap.size() - 1);
  s.v.assign(s.cap.begin(), s.cap.end());
}

void forward(Scratch& s, const VehicleLimits& lim) {
  const std::size_t n = s.ds.size();
  for (std::size_t i = 0; i < n; ++i) {
    const double v02 = s.v[i] * s.v[i];
    const double a1 = acc_bounds(s.out[i], s.v[i], lim).acc;
    const double vpred = std::min(s.cap[i + 1], std::sqrt(v02 + 2.0 * a1 * s.ds[i]));
    const double a = std::min(a1, acc_bounds(s.in[i + 1], vpred, lim).acc);
    s.v[i + 1] = std::min(s.v[i + 1], std::sqrt(v02 + 2.0 * a * s.ds[i]));
  }
}

void backward(Scratch& s, const VehicleLimits& lim) {
  for (std::size_t i = s.ds.size(); i-- > 0;) {
    const double v12 = s.v[i + 1] * s.v[i + 1];
    const double d1 = acc_bounds(s.in[i + 1], s.v[i + 1], lim).dec;
    const double vpred = std::min(s.cap[i], std::sqrt(v12 + 2.0 * d1 * s.ds[i]));
    const double d = std::min(d1, acc_bounds(s.out[i], vpred, lim).dec);
    s.v[i] = std::min(s.v[i], std::sqrt(v12 + 2.0 * d * s.ds[i]));
  }
}

/// The time-optimal speeds: rest-to-rest / bounded ends (the two passes once),
/// or periodic (the last sample is the first again; passes repeated until the
/// speed there stops changing).
void passes(Scratch& s, const VehicleLimits& lim, bool periodic, double v_start_max, double v_end_max) {
  const std::size_t last = s.v.size() - 1;
  if (!periodic) {
    s.v[0] = std::min(s.v[0], v_start_max);
    s.v[last] = std::min(s.v[last], v_end_max);
    forward(s, lim);
    backward(s, lim);
    return;
  }
  // p₁ is one point: the closing curve's end geometry limits the start as well.
  s.in[0] = s.in[last];
  s.out[last] = s.out[0];
  const double c = std::min(s.cap[0], s.cap[last]);
  s.cap[0] = s.cap[last] = s.v[0] = s.v[last] = c;
  for (int round = 0; round < kMaxPeriodicRounds; ++round) {
    const double before = s.v[0];
    forward(s, lim);
    s.v[0] = std::min(s.v[0], s.v[last]);
    s.v[last] = s.v[0];
    backward(s, lim);
    s.v[0] = std::min(s.v[0], s.v[last]);
    s.v[last] = s.v[0];
    if (s.v[0] == before && round > 0) break;
  }
}

double piece_time_at(const Scratch& s, std::size_t i, const VehicleLimits& lim) {
  const double v0 = s.v[i], v1 = s.v[i + 1];
  const AccBounds b0 = acc_bounds(s.out[i], v0, lim);
  const AccBounds b1 = acc_bounds(s.in[i + 1], v1, lim);
  const double vc = std::max({v0, v1, std::min(s.cap[i], s.cap[i + 1])});
  return piece_time(v0, v1, s.ds[i], std::min(b0.acc, b1.acc), std::min(b0.dec, b1.dec), vc);
}

double total_time(const Scratch& s) {
  double t = 0.0;
  for (double d : s.dt) t += d;
  return t;
}

/// The pieces' times into s.dt; lowers the caps at both ends of every piece
/// whose finite-difference acceleration exceeds kCertifiedShare of a limit.
/// Returns whether none did.
bool time_and_check(Scratch& s, const VehicleLimits& lim, bool last_round, bool certify) {
  bool ok = true;
  s.dt.resize(s.ds.size());
  for (std::size_t i = 0; i < s.ds.size(); ++i) {
    const double dt = s.dt[i] = piece_time_at(s, i, lim);
    if (!certify || !(dt > 0.0) || !std::isfinite(dt)) continue;
    const Vec3 dv = s.v[i + 1] * s.in[i + 1].dir - s.v[i] * s.out[i].dir;
    // The mean velocity over the piece too: a piece flown at one end's speed cap
    // from near its start exceeds the other end's (a rising climb).
    const Vec3 dp = s.pos[i + 1] - s.pos[i];
    const double r = std::max({std::sqrt(dv.x() * dv.x() + dv.y() * dv.y()) / lim.a_hor, std::abs(dv.z()) / lim.a_ver,
                               std::sqrt(dp.x() * dp.x() + dp.y() * dp.y()) / lim.v_hor, std::abs(dp.z()) / lim.v_ver}) /
                     dt;
    if (r <= kCertifiedShare) continue;
    ok = false;
    // The radial part scales with v², the tangential one about with v: the
    // square root of the excess, a little more each round; the last round
    // halves the speeds, which no piece can resist for long.
    const double f = last_round ? 0.5 : std::min(0.995, std::sqrt(kCertifiedShare / r));
    s.cap[i] = std::min(s.cap[i], f * s.v[i]);
    s.cap[i + 1] = std::min(s.cap[i + 1], f * s.v[i + 1]);
  }
  return ok;
}

/// The time-optimal speeds (passes) and the pieces' times in s.dt; `certify`:
/// also whose finite differences keep the limits (time_and_check) — what the
/// profile a user flies gets; E(Γ) inside the optimisers does without (rounds of
/// re-solving on every probe of a random chain cost 10× the time; the profile
/// is at most a few per cent slower than the uncertified E(Γ)).
void solve(Scratch& s, const VehicleLimits& lim, bool periodic, double v_start_max, double v_end_max, bool certify = false) {
  for (int round = 0;; ++round) {
    passes(s, lim, periodic, v_start_max, v_end_max);
    if (time_and_check(s, lim, round + 2 >= kMaxCertifyRounds, certify) || round + 1 >= kMaxCertifyRounds) return;
    s.v.assign(s.cap.begin(), s.cap.end());
  }
}

void check(const BezierChain& chain, const VehicleLimits& lim, double ds_m) {
  lim.validate();
  if (!(ds_m > 0.0) || !std::isfinite(ds_m)) throw_usage_error("the sampling step of the speed profile must be positive");
  (void)chain;
}

}  // namespace

VehicleLimits VehicleLimits::paper() { return {1.2, 0.5, 1.2, 0.5}; }

void VehicleLimits::validate() const {
  const auto positive = [](double x) { return x > 0.0 && std::isfinite(x); };
  if (!positive(v_hor)) throw_usage_error("`v_hor` must be a positive speed (m/s)");
  if (!positive(v_ver)) throw_usage_error("`v_ver` must be a positive speed (m/s)");
  if (!positive(a_hor)) throw_usage_error("`a_hor` must be a positive acceleration (m/s^2)");
  if (!positive(a_ver)) throw_usage_error("`a_ver` must be a positive acceleration (m/s^2)");
}

double SpeedProfile::max_speed() const {
  double m = 0.0;
  for (const ProfileSample& s : samples) m = std::max(m, s.speed);
  return m;
}

SpeedProfile speed_profile(const BezierChain& chain, const VehicleLimits& limits, bool periodic, double ds_m, bool certify) {
  check(chain, limits, ds_m);
  if (periodic && !chain.closed) throw_usage_error("`loop` needs a closed trajectory");
  SpeedProfile out;
  const std::size_t nc = chain.curves();
  if (nc == 0) return out;
  Scratch& s = scratch();
  s.keep_params = true;
  sample_window(chain, limits, 0, nc, ds_m, s);
  s.keep_params = false;
  solve(s, limits, periodic, 0.0, 0.0, certify);
  out.curve_time_s.assign(nc, 0.0);
  out.samples.resize(s.v.size());
  double t = 0.0, arc = 0.0;
  for (std::size_t i = 0; i < s.v.size(); ++i) {
    ProfileSample& q = out.samples[i];
    q.s = arc;
    q.t = t;
    q.curve = s.curve[i];
    q.param = s.param[i];
    q.p = chain.point(q.curve, q.param);
    q.speed = s.v[i];
    const Vec3 d1 = chain.derivative(q.curve, q.param);
    const double sp = d1.norm();
    q.v = sp > 0.0 ? Vec3(d1 * (q.speed / sp)) : Vec3::Zero();
    q.curvature = chain.curvature(q.curve, q.param);
    const Geo& g = s.out[i];
    q.curvature_h = g.h > kTinyShare ? g.lat / (g.h * g.h) : (g.lat > 0.0 ? kInf : 0.0);
    if (i + 1 < s.v.size()) {
      const double dt = s.dt[i];
      q.tangential_acc = (s.v[i + 1] * s.v[i + 1] - s.v[i] * s.v[i]) / (2.0 * s.ds[i]);
      out.curve_time_s[q.curve] += dt;
      t += dt;
      arc += s.ds[i];
    }
  }
  // The last sample ends the last curve (t = 1), not the start of another.
  out.samples.back().curve = nc - 1;
  out.samples.back().param = 1.0;
  out.time_s = t;
  out.length_m = arc;
  return out;
}

double travel_time(const BezierChain& chain, const VehicleLimits& limits, bool periodic, double ds_m) {
  check(chain, limits, ds_m);
  if (periodic && !chain.closed) throw_usage_error("`loop` needs a closed trajectory");
  const std::size_t nc = chain.curves();
  if (nc == 0) return 0.0;
  Scratch& s = scratch();
  sample_window(chain, limits, 0, nc, ds_m, s);
  solve(s, limits, periodic, 0.0, 0.0);
  return total_time(s);
}

double window_time(const BezierChain& chain, const VehicleLimits& limits, std::size_t first, std::size_t count,
                   double v_start_max, double v_end_max, double ds_m) {
  check(chain, limits, ds_m);
  if (count == 0 || chain.curves() == 0) return 0.0;
  Scratch& s = scratch();
  sample_window(chain, limits, first, count, ds_m, s);
  solve(s, limits, false, std::max(0.0, v_start_max), std::max(0.0, v_end_max));
  return total_time(s);
}

std::vector<double> joint_speeds(const BezierChain& chain, const VehicleLimits& limits, bool periodic, double ds_m,
                                 double* time_s) {
  check(chain, limits, ds_m);
  if (periodic && !chain.closed) throw_usage_error("`loop` needs a closed trajectory");
  std::vector<double> out(chain.joints.size(), 0.0);
  const std::size_t nc = chain.curves();
  if (time_s) *time_s = 0.0;
  if (nc == 0) return out;
  Scratch& s = scratch();
  sample_window(chain, limits, 0, nc, ds_m, s);
  solve(s, limits, periodic, 0.0, 0.0);
  for (std::size_t j = 0; j < chain.joints.size(); ++j) out[j] = s.v[s.joint[j]];
  if (time_s) *time_s = total_time(s);
  return out;
}

}  // namespace vantage::plan::trajectory
