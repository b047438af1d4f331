#include "vantage/optimize/altitude_optimizer.hpp"

#include <nlopt.hpp>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <numeric>
#include <optional>

#include "incremental_coverage.hpp"
#include "incremental_gsd.hpp"
#include "vantage/core/budget.hpp"
#include "vantage/core/clock.hpp"
#include "vantage/core/error.hpp"
#include "vantage/core/parallel.hpp"
#include "vantage/core/rng.hpp"
#include "vantage/core/sort_ids.hpp"
#include "vantage/optimize/plan_evaluation.hpp"

namespace vantage::optimize {

namespace {

// Multi-start stage: stratified random probes per waypoint visit (one per stratum of the
// allowed heights). Three strata find the bracket of a monotone coverage curve and catch a
// second branch of a non-monotone one (coverage that falls again with height: range limits,
// overhangs) at a cost of three footprint traces.
constexpr int kProbes = 3;
// COBYLA evaluations per visit inside the bracket. On the step-shaped coverage curve COBYLA
// needs 7–12 evaluations to bring a 20 m bracket to 0.25 m (measured on synthetic curves);
// the bracket is usually narrower, and the cap bounds the cost of a visit.
constexpr int kLocalMaxEvals = 8;
// Phase A only needs the height roughly: phase B lowers every waypoint afterwards with the full
// tolerance, so phase A stops at 4× the tolerance and half the evaluations.
constexpr int kRaiseLocalMaxEvals = 4;
constexpr double kRaiseToleranceFactor = 4.0;
// GSD objectives, phase B: stratified probes over the whole allowed range (the best height need
// not lie below the current one: a higher waypoint can take over a neighbour's blurry samples),
// then COBYLA around the best of them. Each evaluation traces the waypoint's whole footprint.
constexpr int kGsdProbes = 3;
constexpr int kGsdLocalMaxEvals = 4;
// A move must lower the objective by this relative amount (fixed-point sums are exact, so this
// only stops moves that trade nothing).
constexpr double kGsdImprovement = 1e-9;
// Waypoints optimised concurrently (a batch holds waypoints whose footprints cannot overlap).
constexpr std::size_t kMaxBatch = 16;
// How far down the visiting order a batch looks for compatible waypoints (bounds the O(n²) scan
// and keeps the order roughly highest-first).
constexpr std::size_t kBatchLookahead = 64;
// The Voronoi start aims 5 cm beyond each sample so that float rounding in the cone test does
// not drop the farthest one.
constexpr double kCoverMarginM = 0.05;
// The kernel's filter for a GSD probe of camera `camera`: trace a sample only when the probe
// can change its best GSD (IncrementalGsd::could_improve).
struct ProbeFilter {
  const detail::IncrementalGsd* gsd;
  std::uint32_t camera;
  static bool keep(const void* ctx, std::uint32_t s, float d2) {
    const auto& f = *static_cast<const ProbeFilter*>(ctx);
    return f.gsd->could_improve(f.camera, s, d2);
  }
  static bool keep_bucket(const void* ctx, std::uint32_t b, float min_d2) {
    const auto& f = *static_cast<const ProbeFilter*>(ctx);
    return f.gsd->could_improve_bucket(f.camera, b, min_d2);
  }
  // The complement of keep: the samples a probe left untraced.
  static bool skip(const void* ctx, std::uint32_t s, float d2) { return !keep(ctx, s, d2); }
};

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

double round_mm(double z) { return std::round(z * 1000.0) / 1000.0; }

enum class Phase {
  kRaise,  ///< A: more coverage; move only for strictly more
  kLower,  ///< B: lowest height whose coverage keeps the floor
};

// One evaluated height of a visit.
struct Probe {
  double u = 0.0;  // position in the concatenated allowed intervals
  double z = 0.0;
  std::int64_t gain = 0;         // area units the waypoint adds to what the others cover
  double gsd_ratio_bound = 0.0;  // the plan's GSD ratio with this height (GSD mode; safe-side bound)
  bool gsd_ok = true;
};

// The allowed heights of one waypoint as one coordinate u ∈ [0, length]: NLopt then sees a box
// although clearance and separation cut the range into pieces.
struct AllowedMap {
  std::vector<ZInterval> iv;
  std::vector<double> start;  // u at the start of each interval
  double length = 0.0;

  explicit AllowedMap(std::vector<ZInterval> intervals) : iv(std::move(intervals)) {
    for (const auto& i : iv) {
      start.push_back(length);
      length += i.hi - i.lo;
    }
  }
  bool empty() const { return iv.empty(); }
  double to_z(double u) const {
    u = std::clamp(u, 0.0, length);
    std::size_t k = static_cast<std::size_t>(std::upper_bound(start.begin(), start.end(), u) - start.begin()) - 1;
    const double z = round_mm(iv[k].lo + (u - start[k]));
    return std::clamp(z, iv[k].lo, iv[k].hi);
  }
  std::optional<double> to_u(double z) const {
    for (std::size_t k = 0; k < iv.size(); ++k)
      if (z >= iv[k].lo - 1e-9 && z <= iv[k].hi + 1e-9) return start[k] + std::clamp(z - iv[k].lo, 0.0, iv[k].hi - iv[k].lo);
    return std::nullopt;
  }
  // Nearest allowed z (the higher one on a tie: higher is the safer side for coverage).
  double nearest(double z) const {
    double best = iv.front().lo, bd = kInf;
    for (const auto& i : iv) {
      const double c = std::clamp(z, i.lo, i.hi), d = std::abs(c - z);
      if (d < bd || (d == bd && c > best)) best = c, bd = d;
    }
    return best;
  }
};

class Optimizer {
 public:
  Optimizer(const coverage::VisibilityKernel& kernel, const AltitudeConstraints& constraints)
      : kernel_(kernel),
        con_(constraints),
        p_(constraints.params()),
        n_(constraints.size()),
        cov_(kernel, constraints.size()),
        t0_(std::chrono::steady_clock::now()) {
    build_conflicts();
    // Without range, GSD or incidence limits a higher camera sees a superset on a 2.5D target
    // (its rays to a top-surface sample only rise and its cone only grows); overhangs aside.
    const auto& vo = kernel.options();
    monotone_ = !std::isfinite(vo.max_range_m) && !std::isfinite(vo.max_gsd_cm) && vo.max_incidence_deg >= 90.0;
    if (p_.max_gsd_ratio) best_range_.assign(kernel.target().size(), static_cast<float>(kInf));
    if (p_.objective != Objective::kHeightMean) {
      std::vector<Vec2> xy(n_);
      for (std::size_t i = 0; i < n_; ++i) xy[i] = con_.xy(i);
      gsd_.emplace(kernel, cov_, std::move(xy), p_.objective == Objective::kGsdP95);
    }
  }

  OptimizeResult run(const std::vector<double>& initial_z, const std::vector<std::vector<double>>& references);

 private:
  // ---- setup
  void build_conflicts();
  std::vector<double> repair(std::vector<double> z) const;
  std::vector<double> voronoi_cover_start() const;
  // Covered units of plan z by one accumulate, and for a GSD objective an estimate of its
  // value from the kernel's single-precision best ranges (within ~1e-6 of the exact fixed
  // point for the mean, one 1e-4 histogram bin for the p95).
  struct Measured {
    std::int64_t units = 0;
    double estimate = std::numeric_limits<double>::quiet_NaN();
  };
  Measured measure(const std::vector<double>& z);
  // One full audit of plan z, counted as one evaluation.
  coverage::CoverageResult accumulate_plan(const std::vector<double>& z);
  void load_state(const std::vector<double>& z);
  double mean_height(const std::vector<double>& z) const {
    double s = 0.0;
    for (std::size_t i = 0; i < n_; ++i) s += con_.height_above_surface(i, z[i]);
    return s / static_cast<double>(n_);
  }
  Vec3 position(std::size_t i, double z) const { return Vec3(con_.xy(i).x(), con_.xy(i).y(), z); }

  // ---- search
  struct VisitOutcome {
    bool changed = false;
    double z = 0.0;
    bool traced = false;  // `seen` holds what the waypoint sees at z (unsorted)
    std::vector<std::uint32_t> seen;
  };
  struct GsdContext;
  struct Visit;
  VisitOutcome visit(std::size_t i, const std::vector<std::uint32_t>& current_set, Phase phase, std::int64_t slack_units,
                     std::uint64_t salt, const GsdContext* gsd) const;
  std::optional<Probe> current_probe(std::size_t i, const AllowedMap& map, const std::vector<std::uint32_t>& current_set,
                                     const GsdContext* gsd) const;
  void probe_heights(Visit& v, const std::optional<Probe>& cur, bool lowering, std::uint64_t salt) const;
  static std::int64_t settle_need(Visit& v);
  void narrow(Visit& v, Phase phase) const;
  Probe evaluate(std::size_t i, const AllowedMap& map, double u, const GsdContext* gsd) const;
  VisitOutcome visit_objective(std::size_t i, const std::vector<std::uint32_t>& current_set, std::int64_t slack_units,
                               std::uint64_t salt, const GsdContext* gsd);
  bool gsd_objective() const { return gsd_.has_value(); }
  double objective_now() const { return p_.objective == Objective::kGsdP95 ? gsd_->p95_cm() : gsd_->mean_cm(); }
  void choose_lowering_start(const std::vector<std::vector<double>>& candidates, const std::vector<Measured>& measured);
  void verify_incremental();
  void run_phase(Phase phase, int max_sweeps);
  bool budget_spent();

  // ---- GSD-ratio bookkeeping (only with max_gsd_ratio)
  struct GsdContext {
    std::vector<float> others_range;         // per sample: best slant range among the other waypoints (inf: none)
    std::vector<std::uint32_t> top, bottom;  // samples the others see, by others_range desc / asc
    double limit = kInf;
  };
  // 1e-6 keeps the ratio on the safe side of the kernel's float ranges.
  static bool keeps_gsd(double ratio_bound, const GsdContext& c) { return ratio_bound <= c.limit * (1.0 - 1e-6); }
  // One visit's state: the heights evaluated so far and the gain a height must reach.
  struct Visit {
    std::size_t i;
    const AllowedMap* map;
    const GsdContext* gsd;
    std::vector<Probe> probes;
    std::int64_t need;
    bool meets(const Probe& p) const { return p.gsd_ok && p.gain >= need; }
    // The probe within 0.5 mm of u in the coordinate (the first or the last such), or nullptr.
    const Probe* probe_at(double u, bool last) const;
  };
  GsdContext gsd_context(std::size_t i, const std::vector<std::uint32_t>& old_set) const;
  double gsd_ratio_with(std::size_t i, double z, const std::vector<std::uint32_t>& sorted_ids, const GsdContext& ctx) const;
  void gsd_update(std::size_t i, GsdContext& ctx);
  double plan_gsd_ratio(const std::vector<double>& z);
  void raise_for_gsd_ratio();
  double sample_range(std::size_t i, double z, std::uint32_t s) const {
    const auto& t = kernel_.target();
    const double dx = con_.xy(i).x() - t.x[s], dy = con_.xy(i).y() - t.y[s], dz = z - t.z[s];
    return std::sqrt(dx * dx + dy * dy + dz * dz);
  }

  const coverage::VisibilityKernel& kernel_;
  const AltitudeConstraints& con_;
  const AltitudeParams& p_;
  const std::size_t n_;
  detail::IncrementalCoverage cov_;
  std::chrono::steady_clock::time_point t0_;
  std::vector<std::vector<std::uint32_t>> conflicts_;  // sorted neighbour lists
  std::vector<double> z_;
  std::vector<char> dirty_;
  std::vector<float> best_range_;              // GSD mode: per-sample best slant range of the plan
  std::optional<detail::IncrementalGsd> gsd_;  // GSD objectives: per-sample best two GSDs
  bool gsd_live_ = false;                      // gsd_ matches the counts (phase B of a GSD objective)
  int lower_round_ = 0;                        // rounds of phase B so far
  double incremental_error_ = 0.0;
  std::uint64_t incremental_checks_ = 0;
  std::int64_t floor_units_ = 0;
  mutable std::atomic<std::uint64_t> evaluations_{0}, traces_{0}, rays_{0};
  OptimizeStatus status_ = OptimizeStatus::kConverged;
  bool stopped_ = false;
  bool monotone_ = true;
  int sweeps_ = 0;
};

// Two waypoints conflict when their footprints can share a sample at any allowed height, or when
// the separation couples them: only non-conflicting waypoints are optimised concurrently, and a
// move marks only its conflicts for revisiting.
void Optimizer::build_conflicts() {
  const auto& t = kernel_.target();
  double zmin = kInf;
  for (double z : t.z) zmin = std::min(zmin, z);
  const auto& vo = kernel_.options();
  double cap = vo.max_range_m;
  if (std::isfinite(vo.max_gsd_cm)) cap = std::min(cap, vo.optics.range_for_gsd_m(vo.max_gsd_cm));
  // A footprint sample lies within (z − z_s)·tan(α/2) of the waypoint (eq. 6); two cells of
  // margin absorb the float cone test.
  const double margin = 2.0 * std::max(t.resolution_m, 0.01) + 0.1;
  std::vector<double> reach(n_);
  for (std::size_t i = 0; i < n_; ++i) reach[i] = std::min(vo.cone.footprint_radius(con_.hi_z(i) - zmin), cap) + margin;
  const double max_reach = n_ ? *std::max_element(reach.begin(), reach.end()) : 0.0;
  std::vector<std::uint32_t> order(n_);
  std::iota(order.begin(), order.end(), 0u);
  std::sort(order.begin(), order.end(), [&](std::uint32_t a, std::uint32_t b) {
    return con_.xy(a).x() < con_.xy(b).x() || (con_.xy(a).x() == con_.xy(b).x() && a < b);
  });
  conflicts_.assign(n_, {});
  for (std::size_t a = 0; a < n_; ++a)
    for (std::size_t b = a + 1; b < n_ && con_.xy(order[b]).x() - con_.xy(order[a]).x() <= 2.0 * max_reach; ++b) {
      const std::uint32_t i = order[a], j = order[b];
      if ((con_.xy(i) - con_.xy(j)).norm() <= reach[i] + reach[j]) {
        conflicts_[i].push_back(j);
        conflicts_[j].push_back(i);
      }
    }
  for (const auto& pr : con_.close_pairs()) {
    conflicts_[pr.i].push_back(pr.j);
    conflicts_[pr.j].push_back(pr.i);
  }
  for (auto& c : conflicts_) {
    std::sort(c.begin(), c.end());
    c.erase(std::unique(c.begin(), c.end()), c.end());
  }
}

// Moves each z into its allowed set, in index order (so a later waypoint sees the earlier ones'
// final heights); a waypoint with no room for the separation keeps its nearest clearance-feasible
// height and stays reported as a violation.
std::vector<double> Optimizer::repair(std::vector<double> z) const {
  for (std::size_t i = 0; i < n_; ++i) {
    if (!std::isfinite(z[i])) z[i] = con_.hi_z(i);
    AllowedMap map(con_.allowed(i, z));
    if (map.empty()) map = AllowedMap(con_.clearance_feasible(i));
    if (!map.to_u(z[i])) z[i] = map.nearest(z[i]);
    z[i] = round_mm(z[i]);
  }
  return z;
}

// Each target sample is assigned to its nearest waypoint in XY; the waypoint must fly high enough
// that the sample lies inside its cone (eq. 6: R(z_s) = (z − z_s)·tan(α/2)). Occlusion is left to
// the search. The XY nearest-neighbour search runs on a uniform grid of waypoints.
std::vector<double> Optimizer::voronoi_cover_start() const {
  const auto& t = kernel_.target();
  const camera::ConeCamera& cone = kernel_.options().cone;
  double xl = kInf, yl = kInf, xh = -kInf, yh = -kInf;
  for (std::size_t i = 0; i < n_; ++i) {
    xl = std::min(xl, con_.xy(i).x()), xh = std::max(xh, con_.xy(i).x());
    yl = std::min(yl, con_.xy(i).y()), yh = std::max(yh, con_.xy(i).y());
  }
  const double span = std::max({xh - xl, yh - yl, 1.0});
  const int g = std::max(1, static_cast<int>(std::sqrt(static_cast<double>(n_))));
  const double cell = span / g * 1.0001;
  std::vector<std::vector<std::uint32_t>> grid(static_cast<std::size_t>(g) * g);
  auto cell_of = [&](double x, double y) {
    const int ci = std::clamp(static_cast<int>((x - xl) / cell), 0, g - 1);
    const int cj = std::clamp(static_cast<int>((y - yl) / cell), 0, g - 1);
    return std::pair<int, int>{ci, cj};
  };
  for (std::size_t i = 0; i < n_; ++i) {
    const auto [ci, cj] = cell_of(con_.xy(i).x(), con_.xy(i).y());
    grid[static_cast<std::size_t>(cj) * g + ci].push_back(static_cast<std::uint32_t>(i));
  }
  std::vector<double> need(n_, -kInf);
  for (std::size_t s = 0; s < t.size(); ++s) {
    const Vec2 q(t.x[s], t.y[s]);
    const auto [ci, cj] = cell_of(q.x(), q.y());
    double best = kInf;
    std::uint32_t arg = 0;
    // Rings of cells around the sample's cell; stop once a ring cannot hold anything nearer.
    for (int ring = 0; ring <= g; ++ring) {
      const double ring_min = (ring - 1) * cell;  // distance bound of cells in this ring
      if (ring > 0 && best < ring_min) break;
      for (int dj = -ring; dj <= ring; ++dj)
        for (int di = -ring; di <= ring; ++di) {
          if (std::max(std::abs(di), std::abs(dj)) != ring) continue;
          const int a = ci + di, b = cj + dj;
          if (a < 0 || b < 0 || a >= g || b >= g) continue;
          for (std::uint32_t w : grid[static_cast<std::size_t>(b) * g + a]) {
            const double d = (con_.xy(w) - q).norm();
            if (d < best || (d == best && w < arg)) best = d, arg = w;
          }
        }
    }
    need[arg] = std::max(need[arg], t.z[s] + cone.height_for_radius(best + kCoverMarginM));
  }
  std::vector<double> z(n_);
  for (std::size_t i = 0; i < n_; ++i)
    z[i] = std::clamp(std::isfinite(need[i]) ? need[i] : con_.lo_z(i), con_.lo_z(i), con_.hi_z(i));
  return z;
}

// Covered area units of a whole plan, by one accumulate (faster than per-camera sets).
coverage::CoverageResult Optimizer::accumulate_plan(const std::vector<double>& z) {
  std::vector<Vec3> cams(n_);
  for (std::size_t i = 0; i < n_; ++i) cams[i] = position(i, z[i]);
  auto r = kernel_.accumulate(cams);
  ++evaluations_;
  traces_ += n_;
  rays_ += r.rays_cast;
  return r;
}

Optimizer::Measured Optimizer::measure(const std::vector<double>& z) {
  const auto r = accumulate_plan(z);
  Measured m;
  std::vector<std::pair<float, std::int64_t>> seen;  // (best range, units), for the p95 estimate
  double weighted = 0.0;
  for (std::size_t s = 0; s < r.count.size(); ++s)
    if (r.count[s] > 0) {
      const std::int64_t u = cov_.units(static_cast<std::uint32_t>(s));
      m.units += u;
      weighted += static_cast<double>(u) * r.best_range_m[s];
      if (p_.objective == Objective::kGsdP95) seen.emplace_back(r.best_range_m[s], u);
    }
  const double cm_per_m = kernel_.options().optics.gsd_cm(1.0);
  if (m.units == 0) {
    m.estimate = 0.0;
  } else if (p_.objective == Objective::kGsdMean || p_.objective == Objective::kReconP05) {  // recon-p05: phase B as gsd-mean
    m.estimate = weighted / static_cast<double>(m.units) * cm_per_m;
  } else if (p_.objective == Objective::kGsdP95) {
    std::sort(seen.begin(), seen.end());
    const auto goal = static_cast<std::int64_t>(std::ceil(0.95 * static_cast<double>(m.units)));
    std::int64_t acc = 0;
    for (const auto& [range, u] : seen)
      if ((acc += u) >= goal) {
        m.estimate = range * cm_per_m;
        break;
      }
  }
  return m;
}

void Optimizer::load_state(const std::vector<double>& z) {
  z_ = z;
  std::vector<Vec3> cams(n_);
  for (std::size_t i = 0; i < n_; ++i) cams[i] = position(i, z[i]);
  rays_ += cov_.assign(cams);
  ++evaluations_;
  traces_ += n_;
  if (gsd_live_) gsd_->rebuild(z_);
  if (p_.max_gsd_ratio) {
    std::fill(best_range_.begin(), best_range_.end(), static_cast<float>(kInf));
    for (std::size_t i = 0; i < n_; ++i)
      for (std::uint32_t s : cov_.visible(i))
        best_range_[s] = std::min(best_range_[s], static_cast<float>(sample_range(i, z_[i], s)));
  }
}

bool Optimizer::budget_spent() {
  if (stopped_) return true;
  if (p_.max_evaluations > 0 && evaluations_.load() >= p_.max_evaluations) {
    status_ = OptimizeStatus::kEvaluationBudget;
    stopped_ = true;
  } else if ((p_.max_seconds > 0.0 && seconds_since(t0_) >= p_.max_seconds) ||
             p_.budget.spent()) {  // the caller's budget (the run's --max-seconds)
    status_ = OptimizeStatus::kTimeBudget;
    stopped_ = true;
  }
  return stopped_;
}

// ---- GSD ratio: the plan's ratio is max/min over covered samples of their best slant range
// (GSD is proportional to range). While waypoint i moves, the others' best ranges are fixed, so
// the ratio of a candidate height is exact: samples i sees take min(others, i), the others keep
// the others' range. The extremes of the samples i does not see come from the others' sorted
// extremes (the first one outside i's set; beyond kGsdExtremes of them, the last value bounds
// the rest, which keeps the ratio on the safe side).
constexpr std::size_t kGsdExtremes = 512;

Optimizer::GsdContext Optimizer::gsd_context(std::size_t i, const std::vector<std::uint32_t>& old_set) const {
  GsdContext c;
  c.limit = *p_.max_gsd_ratio;
  c.others_range = best_range_;
  for (const std::uint32_t s : old_set) {
    double best = kInf;
    if (cov_.counts()[s] > 0)
      for (std::uint32_t j : conflicts_[i]) {
        const auto& vj = cov_.visible(j);
        if (std::binary_search(vj.begin(), vj.end(), s)) best = std::min(best, sample_range(j, z_[j], s));
      }
    c.others_range[s] = static_cast<float>(best);
  }
  std::vector<std::uint32_t> seen;
  for (std::size_t s = 0; s < c.others_range.size(); ++s)
    if (std::isfinite(c.others_range[s])) seen.push_back(static_cast<std::uint32_t>(s));
  const std::size_t k = std::min(kGsdExtremes, seen.size());
  auto by_range = [&](std::uint32_t a, std::uint32_t b) {
    return c.others_range[a] < c.others_range[b] || (c.others_range[a] == c.others_range[b] && a < b);
  };
  c.bottom = seen;
  std::partial_sort(c.bottom.begin(), c.bottom.begin() + static_cast<std::ptrdiff_t>(k), c.bottom.end(), by_range);
  c.bottom.resize(k);
  c.top = std::move(seen);
  std::partial_sort(c.top.begin(), c.top.begin() + static_cast<std::ptrdiff_t>(k), c.top.end(),
                    [&](std::uint32_t a, std::uint32_t b) { return by_range(b, a); });
  c.top.resize(k);
  return c;
}

double Optimizer::gsd_ratio_with(std::size_t i, double z, const std::vector<std::uint32_t>& ids, const GsdContext& c) const {
  double hi = 0.0, lo = kInf;
  for (std::uint32_t s : ids) {
    const double r = std::min<double>(c.others_range[s], sample_range(i, z, s));
    hi = std::max(hi, r);
    lo = std::min(lo, r);
  }
  auto first_outside = [&](const std::vector<std::uint32_t>& list) -> double {
    for (std::uint32_t s : list)
      if (!std::binary_search(ids.begin(), ids.end(), s)) return c.others_range[s];
    return list.empty() ? kNaN : c.others_range[list.back()];
  };
  const double out_hi = first_outside(c.top), out_lo = first_outside(c.bottom);
  if (!std::isnan(out_hi)) hi = std::max(hi, out_hi);
  if (!std::isnan(out_lo)) lo = std::min(lo, out_lo);
  return (lo > 0.0 && std::isfinite(lo)) ? hi / lo : 1.0;
}

void Optimizer::gsd_update(std::size_t i, GsdContext& ctx) {
  best_range_ = std::move(ctx.others_range);
  for (std::uint32_t s : cov_.visible(i))
    best_range_[s] = std::min(best_range_[s], static_cast<float>(sample_range(i, z_[i], s)));
}

// Exact ratio of a whole plan from one accumulate (the kernel's best ranges).
double Optimizer::plan_gsd_ratio(const std::vector<double>& z) {
  const auto r = accumulate_plan(z);
  double lo = kInf, hi = 0.0;
  for (std::size_t s = 0; s < r.count.size(); ++s)
    if (r.count[s] > 0) lo = std::min<double>(lo, r.best_range_m[s]), hi = std::max<double>(hi, r.best_range_m[s]);
  return hi > 0.0 ? hi / lo : 1.0;
}

// The global stage of GSD mode. The ratio couples every waypoint (the nearest sample of one and
// the farthest of another), so one waypoint alone can rarely repair it; raising all together
// can, since overlap grows and the spread of ranges shrinks relative to the height. Bisection on
// a common lift of the current plan, to the lowest lift whose ratio is ≤ K (or, if none is, the
// lift with the least ratio of 8 levels).
void Optimizer::raise_for_gsd_ratio() {
  const double k_limit = *p_.max_gsd_ratio;
  if (plan_gsd_ratio(z_) <= k_limit) return;
  const std::vector<double> base = z_;
  double lift_max = 0.0;
  for (std::size_t i = 0; i < n_; ++i) lift_max = std::max(lift_max, con_.hi_z(i) - base[i]);
  auto lifted = [&](double d) {
    std::vector<double> z(n_);
    for (std::size_t i = 0; i < n_; ++i) z[i] = std::min(base[i] + d, con_.hi_z(i));
    return repair(z);
  };
  double lo = 0.0, hi = kNaN, best_d = 0.0, best_r = kInf;
  constexpr int kLevels = 8;
  for (int k = 1; k <= kLevels; ++k) {
    const double d = lift_max * k / kLevels;
    const double r = plan_gsd_ratio(lifted(d));
    if (r < best_r) best_r = r, best_d = d;
    if (r <= k_limit) {
      hi = d;
      break;
    }
    lo = d;
  }
  if (!std::isnan(hi)) {
    while (hi - lo > 4.0 * p_.height_tolerance_m) {
      const double mid = 0.5 * (lo + hi);
      (plan_gsd_ratio(lifted(mid)) <= k_limit ? hi : lo) = mid;
    }
    best_d = hi;
  }
  load_state(lifted(best_d));
}

Probe Optimizer::evaluate(std::size_t i, const AllowedMap& map, double u, const GsdContext* gsd) const {
  Probe p;
  p.u = std::clamp(u, 0.0, map.length);
  p.z = map.to_z(p.u);
  p.u = map.to_u(p.z).value_or(p.u);
  std::vector<std::uint32_t> ids;
  const Vec3 cam = position(i, p.z);
  if (!gsd) {
    // Only samples nobody else sees can change the covered area: the others are not traced.
    rays_ += kernel_.visible_samples_unless(cam, cov_.counts(), cov_.open_per_bucket(), ids);
    p.gain = cov_.sum_units(ids);
  } else {
    rays_ += kernel_.visible_samples(cam, ids);
    p.gain = cov_.fresh_units(ids);
    p.gsd_ratio_bound = gsd_ratio_with(i, p.z, ids, *gsd);
    p.gsd_ok = keeps_gsd(p.gsd_ratio_bound, *gsd);
  }
  ++evaluations_;
  ++traces_;
  return p;
}

// The current height as a probe (its gain: what the waypoint adds now), when it is allowed.
std::optional<Probe> Optimizer::current_probe(std::size_t i, const AllowedMap& map, const std::vector<std::uint32_t>& current_set,
                                              const GsdContext* gsd) const {
  const auto cur_u = map.to_u(z_[i]);
  if (!cur_u) return std::nullopt;
  Probe c;
  c.u = *cur_u;
  c.z = z_[i];
  c.gain = cov_.fresh_units(current_set);
  if (gsd) {
    c.gsd_ratio_bound = gsd_ratio_with(i, c.z, current_set, *gsd);
    c.gsd_ok = keeps_gsd(c.gsd_ratio_bound, *gsd);
  }
  return c;
}

const Probe* Optimizer::Visit::probe_at(double u, bool last) const {
  const Probe* hit = nullptr;
  for (const auto& p : probes)
    if (std::abs(p.u - u) < 5e-4) {
      hit = &p;
      if (!last) break;
    }
  return hit;
}

// Seeded stratified probes: below the current height when lowering (the answer lies there),
// else the top and, where coverage need not grow with height, one per stratum of the range.
void Optimizer::probe_heights(Visit& v, const std::optional<Probe>& cur, bool lowering, std::uint64_t salt) const {
  Rng rng(p_.seed ^ (0x9e3779b97f4a7c15ull * (v.i + 1)) ^ (salt << 1));
  auto find = [&](double u) {
    if (!v.probe_at(u, false)) v.probes.push_back(evaluate(v.i, *v.map, u, v.gsd));
  };
  if (lowering && v.need <= cur->gain) {
    for (int k = 0; k < kProbes; ++k) find(cur->u * (k + rng.uniform01()) / kProbes);
  } else {
    find(v.map->length);
    // Where coverage can only grow with height, the top is where the most is; elsewhere a
    // second branch below it may hold more.
    if (!monotone_)
      for (int k = 0; k < kProbes; ++k) find(v.map->length * (k + rng.uniform01()) / kProbes);
  }
}

// A plan that breaks the GSD bound is only acceptable when nothing evaluated keeps it: then the
// probes with the least violation count as keeping it ("as good a bound as the best probe").
// The need is capped by the best gain among the probes that keep the bound; returns that gain.
std::int64_t Optimizer::settle_need(Visit& v) {
  bool any_ok = false;
  for (const auto& p : v.probes) any_ok = any_ok || p.gsd_ok;
  if (!any_ok) {
    double best_bound = kInf;
    for (const auto& p : v.probes) best_bound = std::min(best_bound, p.gsd_ratio_bound);
    for (auto& p : v.probes) p.gsd_ok = p.gsd_ratio_bound <= best_bound;
  }
  std::int64_t best_gain = std::numeric_limits<std::int64_t>::min();
  for (const auto& p : v.probes)
    if (p.gsd_ok) best_gain = std::max(best_gain, p.gain);
  v.need = std::min(v.need, best_gain);
  return best_gain;
}

// Brackets the lowest height that meets the need between the lowest probe meeting it (ub) and
// the highest probe below that does not (ua), and narrows the bracket with COBYLA (min z s.t.
// need − g(z) ≤ 0); every height it evaluates joins the probes.
void Optimizer::narrow(Visit& v, Phase phase) const {
  double ub = kInf;
  for (const auto& p : v.probes)
    if (v.meets(p)) ub = std::min(ub, p.u);
  double ua = 0.0;
  for (const auto& p : v.probes)
    if (p.u < ub && !v.meets(p) && p.u >= ua) ua = p.u;
  const double tol = p_.height_tolerance_m * (phase == Phase::kRaise ? kRaiseToleranceFactor : 1.0);
  if (!std::isfinite(ub) || ub - ua <= tol) return;
  struct Ctx {
    const Optimizer* self;
    Visit* visit;
    double scale;
  } ctx{this, &v, static_cast<double>(std::max<std::int64_t>(std::abs(v.need), 1))};
  nlopt::opt opt(nlopt::LN_COBYLA, 1);
  opt.set_lower_bounds(std::vector<double>{ua});
  opt.set_upper_bounds(std::vector<double>{ub});
  opt.set_min_objective([](unsigned, const double* x, double*, void*) { return x[0]; }, nullptr);
  opt.add_inequality_constraint(
      [](unsigned, const double* x, double*, void* data) {
        auto& c = *static_cast<Ctx*>(data);
        Visit& vv = *c.visit;
        const Probe* hit = vv.probe_at(x[0], true);
        if (!hit) {
          vv.probes.push_back(c.self->evaluate(vv.i, *vv.map, x[0], vv.gsd));
          hit = &vv.probes.back();
        }
        // need − g ≤ 0, in units of the need so that COBYLA's linear model is O(1); a GSD
        // violation counts as a shortfall of the whole need.
        const double shortfall = static_cast<double>(vv.need - hit->gain) / c.scale;
        return hit->gsd_ok ? shortfall : std::max(shortfall, 0.0) + 1.0;
      },
      &ctx, 0.0);
  opt.set_xtol_abs(tol);
  opt.set_maxeval(phase == Phase::kRaise ? kRaiseLocalMaxEvals : kLocalMaxEvals);
  opt.set_initial_step(std::vector<double>{0.5 * (ub - ua)});
  std::vector<double> x{ub};
  double f = 0.0;
  try {
    opt.optimize(x, f);
  } catch (const std::exception&) {
    // Roundoff or a failed step: the evaluated heights still hold the answer.
  }
}

// One waypoint's 1-D problem with the others fixed. Let g(z) be the area it adds to what the
// others cover. Phase A: need = the largest g found; phase B: need = g(current) − slack. Find
// the lowest allowed z with g(z) ≥ need (and the GSD bound kept): stratified probes bracket it,
// COBYLA narrows the bracket, and the lowest evaluated height that meets the need wins. Reads
// shared state only.
Optimizer::VisitOutcome Optimizer::visit(std::size_t i, const std::vector<std::uint32_t>& current_set, Phase phase,
                                         std::int64_t slack_units, std::uint64_t salt, const GsdContext* gsd) const {
  VisitOutcome out;
  out.z = z_[i];
  const AllowedMap map(con_.allowed(i, z_));
  if (map.empty()) return out;
  Visit v{i, &map, gsd, {}, std::numeric_limits<std::int64_t>::max()};
  // A copy: settle_need may re-mark the probes' GSD flags, the current height keeps its own.
  const std::optional<Probe> cur = current_probe(i, map, current_set, gsd);
  if (cur) v.probes.push_back(*cur);
  const bool lowering = phase == Phase::kLower && cur && cur->gsd_ok;
  if (lowering) v.need = cur->gain - slack_units;
  probe_heights(v, cur, lowering, salt);
  const std::int64_t best_gain = settle_need(v);
  if (phase == Phase::kRaise && cur && cur->gsd_ok && cur->gain >= best_gain) return out;  // nothing to gain
  narrow(v, phase);

  const Probe* best = nullptr;
  for (const auto& p : v.probes)
    if (v.meets(p) && (!best || p.z < best->z)) best = &p;
  if (!best) return out;
  if (cur && std::abs(best->z - cur->z) < 5e-4 && cur->gsd_ok == best->gsd_ok) return out;
  out.changed = true;
  out.z = best->z;
  return out;
}

// Phase B of a GSD objective: waypoint i's height minimising the plan's objective (exact, from
// the best-two state) subject to keeping the coverage floor: stratified probes over the whole
// allowed range, then COBYLA around the best probe. Moves only for a strictly lower objective.
Optimizer::VisitOutcome Optimizer::visit_objective(std::size_t i, const std::vector<std::uint32_t>& current_set,
                                                   std::int64_t slack_units, std::uint64_t salt, const GsdContext* gsd) {
  VisitOutcome out;
  out.z = z_[i];
  const AllowedMap map(con_.allowed(i, z_));
  if (map.empty()) return out;
  const auto cur_u = map.to_u(z_[i]);
  if (!cur_u) return out;
  const std::int64_t need = cov_.fresh_units(current_set) - slack_units;
  struct Eval {
    double u, z, objective;
    bool ok;
    std::vector<std::uint32_t> ids;  // what the probe traced and saw (the samples ProbeFilter keeps)
  };
  const std::vector<std::uint32_t> owned = gsd_->owned(i, current_set);
  auto objective_with = [&](double z, const std::vector<std::uint32_t>& ids) {
    return p_.objective == Objective::kGsdP95 ? gsd_->p95_with(i, z, owned, ids) : gsd_->mean_with(i, z, owned, ids);
  };
  std::vector<Eval> evals;
  auto evaluate_at = [&](double u) -> const Eval& {
    u = std::clamp(u, 0.0, map.length);
    for (const auto& e : evals)
      if (std::abs(e.u - u) < 5e-4) return e;
    const double z = map.to_z(u);
    // Only the samples i could see best (or alone) get a ray: the others keep the others'
    // GSD and coverage whatever i sees, so the objective and the coverage floor are exact
    // from this partial set (2.5–3× fewer rays on a lattice); the accepted move is traced
    // once, for the samples this probe did not trace. Unsorted (the objective reads the old
    // set through its mark).
    std::vector<std::uint32_t> ids;
    const ProbeFilter filter{&*gsd_, static_cast<std::uint32_t>(i)};
    rays_ += kernel_.visible_samples_if(position(i, z), &ProbeFilter::keep, &ProbeFilter::keep_bucket, &filter, ids);
    ++evaluations_;
    ++traces_;
    bool ok = cov_.fresh_units(ids) >= need;
    if (ok && gsd) {
      sort_ids(ids);  // gsd_ratio_with looks samples up in it
      ok = keeps_gsd(gsd_ratio_with(i, z, ids, *gsd), *gsd);
    }
    const double value = objective_with(z, ids);
    evals.push_back({map.to_u(z).value_or(u), z, value, ok, std::move(ids)});
    return evals.back();
  };
  const double current = objective_with(z_[i], current_set);
  evals.push_back({*cur_u, z_[i], current, true, {}});
  Rng rng(p_.seed ^ (0x9e3779b97f4a7c15ull * (i + 1)) ^ (salt << 1));
  // The first round searches the whole range; later rounds (a neighbour moved) refine around
  // the current height, where the answer moved by at most a neighbour's influence.
  if (lower_round_ <= 1)
    for (int k = 0; k < kGsdProbes; ++k) evaluate_at(map.length * (k + rng.uniform01()) / kGsdProbes);
  auto best_eval = [&]() {
    std::size_t b = 0;
    for (std::size_t k = 1; k < evals.size(); ++k) {
      const Eval& e = evals[k];
      if (e.ok && (e.objective < evals[b].objective || (e.objective == evals[b].objective && e.z < evals[b].z))) b = k;
    }
    return b;
  };
  const double start_u = evals[best_eval()].u;
  // COBYLA around the best probe: min objective(u) s.t. need − gain(u) ≤ 0 (a broken GSD ratio
  // counts as a shortfall).
  const double step = map.length / kGsdProbes / (lower_round_ <= 1 ? 1.0 : 2.0);
  if (step > p_.height_tolerance_m) {
    struct Ctx {
      decltype(evaluate_at)* eval;
      double scale;
    } ctx{&evaluate_at, std::max(std::abs(current), 1e-9)};
    nlopt::opt opt(nlopt::LN_COBYLA, 1);
    opt.set_lower_bounds(std::vector<double>{std::max(0.0, start_u - step)});
    opt.set_upper_bounds(std::vector<double>{std::min(map.length, start_u + step)});
    opt.set_min_objective(
        [](unsigned, const double* x, double*, void* data) {
          auto& c = *static_cast<Ctx*>(data);
          return (*c.eval)(x[0]).objective / c.scale;
        },
        &ctx);
    opt.add_inequality_constraint(
        [](unsigned, const double* x, double*, void* data) {
          auto& c = *static_cast<Ctx*>(data);
          return (*c.eval)(x[0]).ok ? -1.0 : 1.0;
        },
        &ctx, 0.0);
    opt.set_xtol_abs(p_.height_tolerance_m);
    opt.set_maxeval(kGsdLocalMaxEvals);
    opt.set_initial_step(std::vector<double>{0.5 * step});
    std::vector<double> x{start_u};
    double f = 0.0;
    try {
      opt.optimize(x, f);
    } catch (const std::exception&) {
      // Roundoff or a failed step: the evaluated heights still hold the answer.
    }
  }
  Eval& best = evals[best_eval()];
  if (!(best.objective < current * (1.0 - kGsdImprovement)) || std::abs(best.z - z_[i]) < 5e-4) return out;
  out.changed = true;
  out.z = best.z;
  // The move's whole set: what the winning probe saw, and the samples it did not trace (the
  // complementary filter, on the same unchanged state): each in-cone sample gets its ray once.
  out.seen = std::move(best.ids);
  const ProbeFilter filter{&*gsd_, static_cast<std::uint32_t>(i)};
  rays_ += kernel_.visible_samples_if(position(i, best.z), &ProbeFilter::skip, &filter, out.seen);
  ++traces_;
  out.traced = true;
  return out;
}

// The full re-evaluation the incremental objective must equal: every waypoint traced afresh and
// the best GSD of each sample summed from scratch, in the same fixed point.
void Optimizer::verify_incremental() {
  const auto& t = kernel_.target();
  std::vector<std::int64_t> best(t.size(), detail::IncrementalGsd::kNone);
  for (std::size_t i = 0; i < n_; ++i) {
    std::vector<std::uint32_t> ids;
    kernel_.visible_samples(position(i, z_[i]), ids);
    for (std::uint32_t s : ids) best[s] = std::min(best[s], gsd_->gsd_q(i, z_[i], s));
  }
  __int128 sum = 0;
  std::int64_t units = 0;
  for (std::size_t s = 0; s < t.size(); ++s)
    if (best[s] != detail::IncrementalGsd::kNone) {
      sum += static_cast<__int128>(cov_.units(static_cast<std::uint32_t>(s))) * best[s];
      units += cov_.units(static_cast<std::uint32_t>(s));
    }
  const double full =
      units > 0 ? static_cast<double>(sum) / static_cast<double>(units) / detail::IncrementalGsd::kQuantaPerCm : 0.0;
  const double inc = gsd_->mean_cm();
  incremental_error_ = std::max(incremental_error_, std::abs(inc - full) / std::max(std::abs(full), 1e-300));
  ++incremental_checks_;
}

// Phase B of a GSD objective starts from the plan with the lowest objective among the phase A
// result and the given plans that keep the floor (the input, the references): descent from it
// then can only end at or below every one of them.
void Optimizer::choose_lowering_start(const std::vector<std::vector<double>>& candidates, const std::vector<Measured>& measured) {
  gsd_live_ = true;
  gsd_->rebuild(z_);
  double best = objective_now();
  // The best plan's state is kept as a copy (a few MB) while a candidate is loaded, instead of
  // being traced again when the candidate loses.
  struct Saved {
    std::vector<double> z;
    detail::IncrementalCoverage cov;
    detail::IncrementalGsd gsd;
    std::vector<float> best_range;
  };
  std::optional<Saved> saved;
  bool loaded_is_best = true;
  // A candidate under the floor or whose estimate is clearly worse is not loaded (a full trace
  // and rebuild); the margins cover the estimate's single precision (mean) and bin width (p95).
  const double margin = p_.objective == Objective::kGsdP95 ? 1e-3 : 1e-5;
  for (std::size_t k = 0; k < candidates.size(); ++k) {
    const auto& c = candidates[k];
    if (c.size() != n_ || !con_.check(c).empty()) continue;
    if (k < measured.size() && (measured[k].units < floor_units_ || measured[k].estimate > best * (1.0 + margin))) continue;
    if (loaded_is_best) saved.emplace(Saved{z_, cov_, *gsd_, best_range_});
    load_state(c);
    const double v = objective_now();
    loaded_is_best = cov_.covered_units() >= floor_units_ && v < best;
    if (loaded_is_best) best = v;
  }
  if (!loaded_is_best) {
    z_ = std::move(saved->z);
    cov_ = std::move(saved->cov);
    *gsd_ = std::move(saved->gsd);
    best_range_ = std::move(saved->best_range);
  }
}

void Optimizer::run_phase(Phase phase, int max_sweeps) {
  std::fill(dirty_.begin(), dirty_.end(), 1);
  for (int sweep = 0; sweep < max_sweeps && !budget_spent(); ++sweep) {
    ++sweeps_;
    if (phase == Phase::kLower) ++lower_round_;
    // Phase B lowers the highest waypoints first: a high waypoint's large footprint would
    // otherwise let its neighbours drop and pin it up there.
    std::vector<std::uint32_t> order;
    for (std::size_t i = 0; i < n_; ++i)
      if (dirty_[i]) order.push_back(static_cast<std::uint32_t>(i));
    if (order.empty()) break;
    if (phase == Phase::kLower)
      std::stable_sort(order.begin(), order.end(), [&](std::uint32_t a, std::uint32_t b) {
        return con_.height_above_surface(a, z_[a]) > con_.height_above_surface(b, z_[b]);
      });
    std::fill(dirty_.begin(), dirty_.end(), 0);
    std::vector<char> done(n_, 0), in_batch(n_, 0);
    bool any_change = false;
    // GSD-ratio mode couples every waypoint through the global ratio, and the percentile probe
    // edits the shared histogram: one at a time. The mean is a ratio of sums over disjoint
    // footprints, so moves that each lower it lower it together (the mediant inequality).
    const bool by_objective = phase == Phase::kLower && gsd_objective();
    const std::size_t batch_cap = p_.max_gsd_ratio || (by_objective && p_.objective == Objective::kGsdP95) ? 1 : kMaxBatch;
    std::size_t next = 0;
    while (next < order.size() && !budget_spent()) {
      std::vector<std::uint32_t> batch;
      for (std::size_t k = next; k < order.size() && k < next + kBatchLookahead && batch.size() < batch_cap; ++k) {
        const std::uint32_t w = order[k];
        if (done[w]) continue;
        bool clash = false;
        for (std::uint32_t m : batch) clash = clash || std::binary_search(conflicts_[w].begin(), conflicts_[w].end(), m);
        if (clash) continue;
        batch.push_back(w);
        done[w] = 1;
      }
      while (next < order.size() && done[order[next]]) ++next;

      // The floor's slack is shared equally so that the batch together keeps it.
      const std::int64_t slack =
          std::max<std::int64_t>(0, cov_.covered_units() - floor_units_) / static_cast<std::int64_t>(batch.size());
      std::vector<std::vector<std::uint32_t>> old_sets(batch.size());
      for (std::size_t b = 0; b < batch.size(); ++b) old_sets[b] = cov_.remove(batch[b]);
      std::optional<GsdContext> gctx;
      if (p_.max_gsd_ratio) gctx = gsd_context(batch[0], old_sets[0]);
      // The counts now hold the others only, which is what every visit of the batch needs: the
      // batch's footprints are disjoint, so no visit sees another's removal.
      std::vector<VisitOutcome> outcomes(batch.size());
      const std::uint64_t salt = (static_cast<std::uint64_t>(sweeps_) << 1) | (phase == Phase::kLower ? 1u : 0u);
      parallel_for(batch.size(), 1, [&](std::size_t b0, std::size_t b1) {
        for (std::size_t b = b0; b < b1; ++b)
          outcomes[b] = by_objective ? visit_objective(batch[b], old_sets[b], slack, salt, gctx ? &*gctx : nullptr)
                                     : visit(batch[b], old_sets[b], phase, slack, salt, gctx ? &*gctx : nullptr);
      });
      std::vector<std::vector<std::uint32_t>> new_sets(batch.size());
      parallel_for(batch.size(), 1, [&](std::size_t b0, std::size_t b1) {
        for (std::size_t b = b0; b < b1; ++b)
          if (outcomes[b].traced) {
            new_sets[b] = std::move(outcomes[b].seen);
            sort_ids(new_sets[b]);
          } else if (outcomes[b].changed) {
            rays_ += kernel_.visible_samples(position(batch[b], outcomes[b].z), new_sets[b]);
            ++traces_;
          }
      });
      for (std::size_t b = 0; b < batch.size(); ++b) {
        const std::uint32_t w = batch[b];
        if (outcomes[b].changed) {
          z_[w] = outcomes[b].z;
          cov_.insert(w, std::move(new_sets[b]));
          any_change = true;
          for (std::uint32_t nb : conflicts_[w]) dirty_[nb] = 1;
        } else {
          cov_.insert(w, std::move(old_sets[b]));
        }
      }
      if (gctx && outcomes[0].changed) gsd_update(batch[0], *gctx);
      if (gsd_live_) {
        bool moved = false;
        for (std::size_t b = 0; b < batch.size(); ++b)
          if (outcomes[b].changed) {
            gsd_->move(batch[b], z_[batch[b]], old_sets[b], cov_.visible(batch[b]), z_, conflicts_[batch[b]]);
            moved = true;
          }
        if (moved && p_.verify_incremental) verify_incremental();
      }
    }
    if (!any_change) break;
  }
}

OptimizeResult Optimizer::run(const std::vector<double>& initial_z, const std::vector<std::vector<double>>& references) {
  OptimizeResult res;
  dirty_.assign(n_, 1);
  const std::int64_t total = cov_.total_units();

  // Plans the result must reach: the input (moved into the feasible set) and every reference
  // that keeps the constraints.
  const std::vector<double> input = repair(initial_z);
  const Measured input_measured = measure(input);
  std::int64_t hard_floor = input_measured.units;
  std::vector<double> best_reference = input;
  std::int64_t best_reference_units = hard_floor;
  std::vector<Measured> start_measured{input_measured};  // input, then each reference
  for (const auto& ref : references) {
    start_measured.emplace_back();
    if (ref.size() != n_ || !con_.check(ref).empty()) continue;
    const Measured m = measure(ref);
    start_measured.back() = m;
    if (m.units > best_reference_units) best_reference = ref, best_reference_units = m.units;
    hard_floor = std::max(hard_floor, m.units);
  }

  // Phase A from the Voronoi cover start; if it cannot reach a reference, from that reference.
  // With monotone coverage a neighbour's rise only shrinks what a waypoint can add, so a second
  // round of phase A would find nothing.
  const int raise_sweeps = monotone_ ? 1 : p_.max_sweeps;
  floor_units_ = 0;
  load_state(repair(voronoi_cover_start()));
  res.start = "voronoi_cover";
  if (p_.max_gsd_ratio) raise_for_gsd_ratio();
  run_phase(Phase::kRaise, raise_sweeps);
  if (cov_.covered_units() < best_reference_units && !stopped_) {
    const std::vector<double> saved = z_;
    const std::int64_t saved_units = cov_.covered_units();
    load_state(best_reference);
    run_phase(Phase::kRaise, raise_sweeps);
    if (cov_.covered_units() > saved_units) {
      res.start = best_reference == input ? "input" : "reference";
    } else {
      load_state(saved);
    }
  }
  const std::int64_t max_units = cov_.covered_units();
  res.max_coverage = static_cast<double>(max_units) / static_cast<double>(total);

  if (p_.target_coverage) {
    floor_units_ = static_cast<std::int64_t>(std::ceil(*p_.target_coverage * static_cast<double>(total) - 1e-9));
    if (max_units < floor_units_) {
      if (!stopped_) status_ = OptimizeStatus::kTargetNotReached;
      floor_units_ = max_units;
    }
  } else {
    const auto tau = static_cast<std::int64_t>(std::floor(p_.coverage_tolerance * static_cast<double>(total)));
    floor_units_ = std::min(max_units, std::max(max_units - tau, hard_floor));
  }
  res.floor_coverage = static_cast<double>(floor_units_) / static_cast<double>(total);
  if (gsd_objective()) {
    std::vector<std::vector<double>> starts{input};
    for (const auto& ref : references) starts.push_back(ref);
    choose_lowering_start(starts, start_measured);
  }
  run_phase(Phase::kLower, p_.max_sweeps);
  std::int64_t final_units = cov_.covered_units();
  if (stopped_ && final_units < best_reference_units) {
    // A budget ran out before the search caught up with the input or a reference: the best plan
    // so far is that one.
    z_ = best_reference;
    gsd_live_ = false;  // the state no longer matches z_
    final_units = best_reference_units;
    res.start = best_reference == input ? "input" : "reference";
  }

  if (p_.max_gsd_ratio && status_ == OptimizeStatus::kConverged) {
    double lo = kInf, hi = 0.0;
    for (std::size_t s = 0; s < best_range_.size(); ++s)
      if (cov_.counts()[s] > 0) lo = std::min<double>(lo, best_range_[s]), hi = std::max<double>(hi, best_range_[s]);
    if (hi > 0.0 && hi / lo > *p_.max_gsd_ratio) status_ = OptimizeStatus::kGsdRatioNotMet;
  }
  res.status = status_;
  res.z = z_;
  res.coverage = static_cast<double>(final_units) / static_cast<double>(total);
  res.mean_height_above_surface_m = mean_height(z_);
  if (gsd_objective()) {
    if (!gsd_live_) {
      gsd_live_ = true;
      load_state(z_);
    }
    res.objective_value = objective_now();
  } else {
    res.objective_value = res.mean_height_above_surface_m;
  }
  res.incremental_max_rel_error = incremental_error_;
  res.incremental_checks = incremental_checks_;
  res.evaluations = evaluations_.load();
  res.camera_traces = traces_.load();
  res.rays = rays_.load();
  res.sweeps = sweeps_;
  res.seconds = seconds_since(t0_);
  return res;
}

}  // namespace

std::string_view status_name(OptimizeStatus status) {
  switch (status) {
    case OptimizeStatus::kConverged: return "converged";
    case OptimizeStatus::kEvaluationBudget: return "evaluation_budget";
    case OptimizeStatus::kTimeBudget: return "time_budget";
    case OptimizeStatus::kTargetNotReached: return "target_not_reached";
    case OptimizeStatus::kGsdRatioNotMet: return "gsd_ratio_not_met";
  }
  return "unknown";
}

OptimizeResult optimize_altitudes(const coverage::VisibilityKernel& kernel, const AltitudeConstraints& constraints,
                                  const std::vector<double>& initial_z, const std::vector<std::vector<double>>& reference_plans) {
  if (initial_z.size() != constraints.size())
    throw_usage_error("optimize_altitudes: " + std::to_string(initial_z.size()) + " initial heights for " +
                      std::to_string(constraints.size()) + " waypoints");
  Optimizer opt(kernel, constraints);
  return opt.run(initial_z, reference_plans);
}

}  // namespace vantage::optimize
