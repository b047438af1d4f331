#include "vantage/coverage/line_of_sight.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <functional>

#include "vantage/core/clock.hpp"
#include "vantage/core/error.hpp"
#include "vantage/core/parallel.hpp"

namespace vantage::coverage {

namespace {

constexpr double kSpeedOfLight_mps = 299'792'458.0;
// Boundaries between a sample in sight and one out of it are bisected to this, metres of leg.
constexpr double kBoundary_m = 0.01;
// Fresnel intervals shorter than this (metres of link) are not split: undecided = not clear.
constexpr double kFresnelFinest_m = 1e-3;
constexpr std::size_t kFresnelMaxQueries = 20'000;
// No distance query searches farther: a query's cost grows with the surface inside its radius (over
// a DEM, the cells), and a capped distance is still a lower bound — a long link only splits more.
constexpr double kMaxQueryRadius_m = 100.0;
// No leg is sampled more finely than this many pieces (a 40 km leg at 1 m): beyond, the step grows.
constexpr std::size_t kMaxPiecesPerLeg = 40'000;

double horizontal_distance(const Vec3& a, const Vec3& b) { return (a.head<2>() - b.head<2>()).norm(); }

// Adds [a, b] to stretches, merging with the last one when they touch.
void add_stretch(std::vector<Stretch>& s, double a, double b) {
  if (b <= a) return;
  if (!s.empty() && a <= s.back().second + 1e-9) s.back().second = std::max(s.back().second, b);
  else s.emplace_back(a, b);
}

double stretch_length(const std::vector<Stretch>& s) {
  double sum = 0;
  for (const auto& [a, b] : s) sum += b - a;
  return sum;
}

// Per leg: its samples' states and the counters of the work done.
struct LegWork {
  const scene::Scene& scene;
  const std::vector<Observer>& pilots;
  const std::vector<Observer>& radios;
  const LineOfSightSettings& settings;
  const std::vector<double>& eye_clearance;    // per pilot: distance from the eye to the surface
  const std::vector<double>& radio_clearance;  // per antenna
  double wavelength = 0.0;
  std::size_t rays = 0, queries = 0;

  // Index of the first pilot that sees p, or -1.
  int seen_by(const Vec3& p) {
    for (std::size_t o = 0; o < pilots.size(); ++o) {
      ++rays;
      if (!scene.occluded(pilots[o].position, p)) return static_cast<int>(o);
    }
    return -1;
  }

  double nearest_pilot_m(const Vec3& p) const {
    double d = INFINITY;
    for (const auto& o : pilots) d = std::min(d, horizontal_distance(o.position, p));
    return d;
  }

  bool fresnel_clear(const Vec3& p) {
    for (const auto& r : radios) {
      const FresnelCheck c = fresnel_check(scene, r.position, p, wavelength, settings.fresnel_clear_share);
      queries += c.queries;
      rays += 1;
      if (c.clear) return true;
    }
    return false;
  }

  // The sweep of lines from `e` to every point p of [a, b] (a triangle) is clear when every point
  // of it is off the surface. A point at fraction s of the way from e to p lies within s·h/2 of
  // e + s·(m − e) (m the middle, h = |b − a|), and the distance to the surface is 1-Lipschitz:
  // the line e → m with clearance above s·h/2 certifies the triangle. With `fresnel` it must also
  // clear share·r1 of every link e → p: r1 ≤ sqrt(λ·L·s(1 − s)) with L the longer of |a − e|,
  // |b − e|, so the line to m needs that plus s·h/2. Intervals of the line are split until
  // certified or the budget is spent.
  bool sweep_certified(const Vec3& e, double e_clearance, const Vec3& a, const Vec3& b, bool fresnel) {
    const Vec3 m = 0.5 * (a + b);
    const double h = (b - a).norm(), K = (m - e).norm();
    const double L = std::max((a - e).norm(), (b - e).norm());
    const double zone_k = fresnel ? settings.fresnel_clear_share * std::sqrt(wavelength * L) : 0.0;
    // Upper bound of the need over [s0, s1]: the zone is concave with its top at 1/2, the sweep term rises.
    auto need = [&](double s0, double s1) {
      const double s = std::clamp(0.5, s0, s1);
      return zone_k * std::sqrt(s * (1.0 - s)) + 0.5 * h * s1;
    };
    std::size_t budget = settings.certify_queries;
    const double cap = std::max(kMaxQueryRadius_m, 4.0 * need(0.5, 1.0));  // never below what a piece needs
    auto distance = [&](double s, double radius) {
      ++queries;
      return scene.clearance(e + s * (m - e), std::clamp(radius, 1e-3, cap));
    };
    if (budget < 1) return false;
    --budget;
    struct Iv {
      double s0, d0, s1, d1;
    };
    // Search radii: what a piece of the line could use (its two ends together must exceed its
    // span plus twice its need), so that a query far from everything stays cheap.
    const double d_end = distance(1.0, 2.0 * need(0.5, 1.0) + 0.125 * K + 1e-3);
    if (d_end <= need(1.0, 1.0)) return false;
    std::vector<Iv> work{{0.0, e_clearance, 1.0, d_end}};
    while (!work.empty()) {
      const Iv iv = work.back();
      work.pop_back();
      const double nd = need(iv.s0, iv.s1);
      if (0.5 * (iv.d0 + iv.d1 - K * (iv.s1 - iv.s0)) > nd) continue;
      if (budget == 0) return false;
      --budget;
      const double sm = 0.5 * (iv.s0 + iv.s1);
      const double dm = distance(sm, 2.0 * nd + 0.25 * K * (iv.s1 - iv.s0) + 1e-3);
      if (dm <= need(sm, sm)) return false;
      work.push_back({sm, dm, iv.s1, iv.d1});
      work.push_back({iv.s0, iv.d0, sm, dm});
    }
    return true;
  }

  // Certifies samples first … last (indices into t) by groups: the whole range when it can, else
  // its halves, down to single pieces; `done` marks each certified piece.
  void certify_range(const Vec3& e, double e_clearance, bool fresnel, std::size_t first, std::size_t last,
                     const std::function<Vec3(std::size_t)>& sample, std::vector<char>& done) {
    if (last <= first || settings.certify_queries == 0) return;
    if (sweep_certified(e, e_clearance, sample(first), sample(last), fresnel)) {
      std::fill(done.begin() + static_cast<std::ptrdiff_t>(first), done.begin() + static_cast<std::ptrdiff_t>(last), 1);
      return;
    }
    if (last - first == 1) return;
    const std::size_t mid = first + (last - first) / 2;
    certify_range(e, e_clearance, fresnel, first, mid, sample, done);
    certify_range(e, e_clearance, fresnel, mid, last, sample, done);
  }

  LegSight run(std::size_t from, std::size_t to, const Vec3& a, const Vec3& c) {
    LegSight leg;
    leg.from = from, leg.to = to;
    leg.length_m = (c - a).norm();
    const double L = leg.length_m;
    const std::size_t pieces =
        std::clamp<std::size_t>(static_cast<std::size_t>(std::ceil(L / settings.step_m)), 1, kMaxPiecesPerLeg);
    leg.samples = pieces + 1;
    auto at = [&](double t_m) { return L > 0 ? Vec3(a + (t_m / L) * (c - a)) : a; };
    std::vector<double> t(pieces + 1);
    for (std::size_t k = 0; k <= pieces; ++k) t[k] = L * static_cast<double>(k) / static_cast<double>(pieces);
    double certified = 0.0;
    auto sample = [&](std::size_t k) { return at(t[k]); };
    if (!pilots.empty()) {
      std::vector<int> who(pieces + 1);
      for (std::size_t k = 0; k <= pieces; ++k) who[k] = seen_by(at(t[k]));
      // Runs of samples seen by one observer, certified by groups.
      std::vector<char> cert(pieces, 0);
      for (std::size_t k = 0; k < pieces;) {
        std::size_t end = k;
        while (end < pieces && who[k] >= 0 && who[end + 1] == who[k]) ++end;
        if (end > k) {
          const auto o = static_cast<std::size_t>(who[k]);
          certify_range(pilots[o].position, eye_clearance[o], false, k, end, sample, cert);
        }
        k = std::max(end, k + 1);
      }
      for (std::size_t k = 0; k < pieces; ++k) certified += cert[k] ? t[k + 1] - t[k] : 0.0;
      for (std::size_t k = 0; k < pieces; ++k) {
        const bool s0 = who[k] >= 0, s1 = who[k + 1] >= 0;
        if (s0 && s1) continue;
        if (!s0 && !s1) {
          add_stretch(leg.lost, t[k], t[k + 1]);
          continue;
        }
        // One end in sight: bisect to the boundary.
        double lo = t[k], hi = t[k + 1];
        while (hi - lo > kBoundary_m) {
          const double mid = 0.5 * (lo + hi);
          ((seen_by(at(mid)) >= 0) == s0 ? lo : hi) = mid;
        }
        const double boundary = 0.5 * (lo + hi);
        if (s0) add_stretch(leg.lost, boundary, t[k + 1]);
        else add_stretch(leg.lost, t[k], boundary);
      }
      leg.max_distance_m = 0.0;
      std::vector<double> dist(pieces + 1);
      for (std::size_t k = 0; k <= pieces; ++k)
        leg.max_distance_m = std::max(leg.max_distance_m, dist[k] = nearest_pilot_m(at(t[k])));
      const double limit = settings.vlos_max_distance_m;
      for (std::size_t k = 0; k < pieces; ++k) {
        const bool f0 = dist[k] > limit, f1 = dist[k + 1] > limit;
        if (f0 && f1) add_stretch(leg.beyond_vlos, t[k], t[k + 1]);
        if (f0 == f1) continue;
        double lo = t[k], hi = t[k + 1];
        while (hi - lo > kBoundary_m) {
          const double mid = 0.5 * (lo + hi);
          ((nearest_pilot_m(at(mid)) > limit) == f0 ? lo : hi) = mid;
        }
        const double boundary = 0.5 * (lo + hi);
        if (f0) add_stretch(leg.beyond_vlos, t[k], boundary);
        else add_stretch(leg.beyond_vlos, boundary, t[k + 1]);
      }
    }
    if (!radios.empty()) {
      // Groups of links certified at once (whole stretches high over everything), then the
      // samples no group covered, one link each.
      std::vector<char> clear(pieces + 1, 0);
      for (std::size_t r = 0; r < radios.size(); ++r) {
        std::vector<char> done(pieces, 0);
        certify_range(radios[r].position, radio_clearance[r], true, 0, pieces, sample, done);
        for (std::size_t k = 0; k < pieces; ++k)
          if (done[k]) clear[k] = clear[k + 1] = 1;
      }
      for (std::size_t k = 0; k <= pieces; ++k)
        if (!clear[k]) clear[k] = fresnel_clear(at(t[k])) ? 1 : 0;
      for (std::size_t k = 0; k < pieces; ++k) {
        const int ends = clear[k] + clear[k + 1];
        if (ends == 2) continue;
        // A piece with one clear end counts half (the boundary is not searched: each check is a
        // whole link's worth of distance queries).
        const double mid = 0.5 * (t[k] + t[k + 1]);
        add_stretch(leg.fresnel_blocked,
                    ends == 0  ? t[k]
                    : clear[k] ? mid
                               : t[k],
                    ends == 0  ? t[k + 1]
                    : clear[k] ? t[k + 1]
                               : mid);
      }
    }
    leg.los_lost_m = stretch_length(leg.lost);
    leg.beyond_vlos_m = stretch_length(leg.beyond_vlos);
    if (L > 0) {
      leg.los_share = std::clamp(1.0 - leg.los_lost_m / L, 0.0, 1.0);
      leg.los_certified_share = std::clamp(certified / L, 0.0, 1.0);
      leg.fresnel_share = std::clamp(1.0 - stretch_length(leg.fresnel_blocked) / L, 0.0, 1.0);
    } else {
      // A leg of no length is the one point: in sight or not.
      leg.los_share = leg.lost.empty() && (pilots.empty() || seen_by(a) >= 0) ? 1.0 : 0.0;
      leg.fresnel_share = radios.empty() || fresnel_clear(a) ? 1.0 : 0.0;
    }
    return leg;
  }
};

}  // namespace

void LineOfSightSettings::validate() const {
  if (!(step_m > 0.0) || !std::isfinite(step_m)) throw_usage_error("`los_step` must be a positive number of metres");
  if (!(vlos_max_distance_m > 0.0) || !std::isfinite(vlos_max_distance_m))
    throw_usage_error("`vlos_max_distance` must be a positive number of metres");
  if (!(radio_frequency_ghz > 0.0) || !(radio_frequency_ghz < 1000.0))
    throw_usage_error("`radio_frequency` must be a frequency in GHz (e.g. 2.4 or 5.8)");
  if (!(fresnel_clear_share > 0.0 && fresnel_clear_share <= 1.0)) throw_usage_error("the Fresnel clear share must be in (0, 1]");
}

double wavelength_m(double frequency_ghz) { return kSpeedOfLight_mps / (frequency_ghz * 1e9); }

double fresnel_radius_m(double wavelength, double d1, double d2) {
  return d1 + d2 > 0 ? std::sqrt(std::max(0.0, wavelength * d1 * d2 / (d1 + d2))) : 0.0;
}

FresnelCheck fresnel_check(const scene::Scene& scene, const Vec3& a, const Vec3& b, double wavelength, double share) {
  FresnelCheck out;
  const double L = (b - a).norm();
  if (L <= 0.0) {
    out.clear = true;
    return out;
  }
  if (scene.occluded(a, b)) {
    out.blocked_line = true;
    return out;
  }
  // share·r1 at fraction s of the link; r1 is concave in s with its top in the middle.
  auto zone = [&](double s) { return share * fresnel_radius_m(wavelength, s * L, (1.0 - s) * L); };
  auto zone_max = [&](double s0, double s1) { return zone(std::clamp(0.5, s0, s1)); };
  const double top = zone(0.5);
  // Four pieces first, split where needed: a link high over the ground certifies its long pieces
  // at once. Each distance query searches only as far as its pieces could use (a piece of span σ
  // certifies when both ends are ≥ its zone + σ/2).
  constexpr std::size_t n = 4;
  out.worst_ratio = INFINITY;
  auto distance = [&](double s, double radius) {
    ++out.queries;
    const double d = scene.clearance(a + s * (b - a), std::min(radius, std::max(kMaxQueryRadius_m, 4.0 * top)));
    const double r1 = fresnel_radius_m(wavelength, s * L, (1.0 - s) * L);
    if (r1 > 0) out.worst_ratio = std::min(out.worst_ratio, d / r1);
    return d;
  };
  struct Iv {
    double s0, d0, s1, d1;
  };
  std::vector<double> d(n + 1);
  for (std::size_t k = 0; k <= n; ++k) {
    const double s = static_cast<double>(k) / static_cast<double>(n);
    d[k] = distance(s, top + 0.5 * L / static_cast<double>(n) + 1e-3);
    if (d[k] < zone(s)) return out;
  }
  std::vector<Iv> work;
  for (std::size_t k = n; k-- > 0;) work.push_back({double(k) / double(n), d[k], double(k + 1) / double(n), d[k + 1]});
  while (!work.empty()) {
    const Iv iv = work.back();
    work.pop_back();
    const double span = L * (iv.s1 - iv.s0);
    if (0.5 * (iv.d0 + iv.d1 - span) >= zone_max(iv.s0, iv.s1)) continue;
    if (span <= kFresnelFinest_m || out.queries >= kFresnelMaxQueries) return out;  // undecided: not clear
    const double sm = 0.5 * (iv.s0 + iv.s1);
    const double dm = distance(sm, zone_max(iv.s0, iv.s1) + 0.25 * span + 1e-3);
    if (dm < zone(sm)) return out;
    work.push_back({sm, dm, iv.s1, iv.d1});
    work.push_back({iv.s0, iv.d0, sm, dm});
  }
  out.clear = true;
  return out;
}

Observer observer_at(const scene::Scene& scene, double x, double y, double height_m, const std::string& label,
                     const std::string& option) {
  if (!std::isfinite(x) || !std::isfinite(y)) throw_usage_error(option + ": the position must be two numbers X,Y");
  if (!(height_m > 0.0) || !std::isfinite(height_m))
    throw_usage_error(
        fmt::format("{}: a height of {:g} m puts the eye on or below the surface; give a height above it "
                    "(default 1.8 m)",
                    option, height_m));
  const auto top = scene.top_surface(x, y);
  if (!top) {
    const Aabb3& b = scene.bounds();
    throw_usage_error(
        fmt::format("{}: ({:.2f}, {:.2f}) has no surface under it: outside the site or over a hole in it (the surface spans x "
                    "{:.2f} to {:.2f}, y {:.2f} to {:.2f})",
                    option, x, y, b.min.x(), b.max.x(), b.min.y(), b.max.y()));
  }
  Observer o;
  o.position = Vec3(x, y, top->position.z() + height_m);
  o.height_m = height_m;
  o.label = label;
  o.source = option;
  return o;
}

LineOfSight line_of_sight(const scene::Scene& scene, const std::vector<Vec3>& wps, bool closed,
                          const std::vector<Observer>& pilots, const std::vector<Observer>& radios,
                          const LineOfSightSettings& settings) {
  settings.validate();
  const auto t0 = std::chrono::steady_clock::now();
  LineOfSight out;
  out.pilots = pilots, out.radios = radios, out.settings = settings;
  if (wps.size() < 2) return out;
  std::vector<double> eye_clearance(pilots.size()), radio_clearance(radios.size());
  for (std::size_t o = 0; o < pilots.size(); ++o)
    eye_clearance[o] = scene.clearance(pilots[o].position, pilots[o].height_m + 1.0);
  for (std::size_t o = 0; o < radios.size(); ++o)
    radio_clearance[o] = scene.clearance(radios[o].position, radios[o].height_m + 1.0);
  const std::size_t n = closed ? wps.size() : wps.size() - 1;
  out.legs.resize(n);
  std::vector<std::size_t> rays(n), queries(n);
  parallel_for(n, 1, [&](std::size_t b, std::size_t e) {
    for (std::size_t l = b; l < e; ++l) {
      LegWork w{scene, pilots, radios, settings, eye_clearance, radio_clearance, wavelength_m(settings.radio_frequency_ghz)};
      const std::size_t to = (l + 1) % wps.size();
      out.legs[l] = w.run(l, to, wps[l], wps[to]);
      rays[l] = w.rays, queries[l] = w.queries;
    }
  });
  for (std::size_t l = 0; l < n; ++l) out.rays += rays[l], out.distance_queries += queries[l];
  sum_legs(out);
  out.seconds = seconds_since(t0);
  return out;
}

void sum_legs(LineOfSight& out) {
  // Reduced in leg order: the same sums on any thread count.
  double fresnel_len = 0.0, certified_len = 0.0;
  for (const LegSight& leg : out.legs) {
    out.length_m += leg.length_m;
    out.lost_length_m += leg.los_lost_m;
    out.legs_with_loss += leg.lost.empty() ? 0 : 1;
    out.max_distance_m = std::max(out.max_distance_m, leg.max_distance_m);
    out.beyond_vlos_m += leg.beyond_vlos_m;
    out.legs_beyond_vlos += leg.beyond_vlos.empty() ? 0 : 1;
    fresnel_len += leg.fresnel_share * leg.length_m;
    certified_len += leg.los_certified_share * leg.length_m;
  }
  if (out.length_m > 0) {
    out.fresnel_share = fresnel_len / out.length_m;
    out.certified_share = certified_len / out.length_m;
  }
}

}  // namespace vantage::coverage
