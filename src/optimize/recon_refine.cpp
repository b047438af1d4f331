#include "vantage/optimize/recon_refine.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "vantage/core/error.hpp"
#include "vantage/optimize/plan_evaluation.hpp"

namespace vantage::optimize {

namespace {

// Heights probed per waypoint over its allowed range, then the halvings around the best.
constexpr int kCoarseProbes = 5;
constexpr int kHalvings = 2;
// p05 must rise by more than this to move a waypoint (q is stored as float in the accumulator).
constexpr double kMinRise = 1e-6;

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

std::vector<camera::Pose> nadir_poses(const AltitudeConstraints& c, const std::vector<double>& z) {
  std::vector<camera::Pose> poses;
  for (const Vec3& p : plan_positions(c, z)) poses.push_back({p, camera::Attitude{}});
  return poses;
}

// The point at `share` (0..1) of the total length of disjoint ascending intervals, in whole mm.
double point_at(const std::vector<ZInterval>& iv, double share) {
  double total = 0.0;
  for (const ZInterval& v : iv) total += v.hi - v.lo;
  double left = share * total;
  for (const ZInterval& v : iv) {
    if (left <= v.hi - v.lo) return std::clamp(std::round((v.lo + left) * 1000.0) / 1000.0, v.lo, v.hi);
    left -= v.hi - v.lo;
  }
  return iv.back().hi;
}

// The area-weighted 5th percentile of (q, area): the least q whose cumulative area, ascending,
// reaches 5 % of the total. Sorted as a total order, so the same on any thread count; 0 when empty.
double seen_p05(std::vector<std::pair<float, float>>& v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  double total = 0.0, cum = 0.0;
  for (const auto& [q, a] : v) total += a;
  for (const auto& [q, a] : v)
    if ((cum += a) >= 0.05 * total) return q;
  return v.back().first;
}

bool inside(const std::vector<ZInterval>& iv, double z) {
  return std::any_of(iv.begin(), iv.end(), [&](const ZInterval& v) { return z >= v.lo && z <= v.hi; });
}

// The plan's per-camera visible sets, one re-traced at a time, scored as a whole.
class Scorer {
 public:
  Scorer(const coverage::VisibilityKernel& kernel, const AltitudeConstraints& c, const coverage::ReconstructionOptions& o)
      : kernel_(kernel), con_(c), options_(o) {}

  void trace_all(const std::vector<double>& z) {
    const coverage::VisibleSets sets = kernel_.visible_sets(plan_positions(con_, z));
    sets_.assign(con_.size(), {});
    for (std::size_t c = 0; c < con_.size(); ++c)
      sets_[c].assign(sets.ids.begin() + static_cast<std::ptrdiff_t>(sets.offsets[c]),
                      sets.ids.begin() + static_cast<std::ptrdiff_t>(sets.offsets[c + 1]));
  }

  // The figures of z, where z differs from the traced plan at most in waypoint i (set i is
  // re-traced for z[i]; `keep` makes it the plan's).
  ReconFigures score(const std::vector<double>& z, std::size_t i, bool keep) {
    std::vector<std::uint32_t> mine;
    kernel_.visible_samples(Vec3(con_.xy(i).x(), con_.xy(i).y(), z[i]), mine);
    std::sort(mine.begin(), mine.end());
    std::swap(sets_[i], mine);
    const ReconFigures f = score_traced(z);
    if (!keep) std::swap(sets_[i], mine);
    return f;
  }

  ReconFigures score_traced(const std::vector<double>& z) {
    ++evaluations_;
    coverage::VisibleSets sets;
    sets.offsets.push_back(0);
    for (const auto& s : sets_) {
      sets.ids.insert(sets.ids.end(), s.begin(), s.end());
      sets.offsets.push_back(sets.ids.size());
    }
    const coverage::Target& t = kernel_.target();
    std::vector<char> seen(t.size(), 0);
    for (const std::uint32_t s : sets.ids) seen[s] = 1;
    double area = 0.0, covered = 0.0;  // in sample order: the same sum on any thread count
    for (std::size_t s = 0; s < t.size(); ++s) area += t.area_m2[s], covered += seen[s] ? t.area_m2[s] : 0.0;
    coverage::ReconstructionAccumulator acc(nadir_poses(con_, z), kernel_.options(), options_);
    const coverage::SampleReconstruction q = acc.add(t, sets);
    const coverage::Reconstruction r = acc.finish();
    // The first plan scored (the start) fixes the samples p05 is taken over: a probe that
    // loses one of them scores its q as 0 there, so dropping poorly seen samples from the set
    // cannot raise the percentile.
    if (start_seen_.empty()) start_seen_ = seen;
    std::vector<std::pair<float, float>> seen_q;  // (q, area) of the samples the start sees
    for (std::size_t s = 0; s < t.size(); ++s)
      if (start_seen_[s]) seen_q.emplace_back(seen[s] ? q.recon[s] : 0.0f, t.area_m2[s]);
    return {seen_p05(seen_q), r.p05, r.mean, r.share_at_target, area > 0.0 ? covered / area : 0.0};
  }

  std::uint64_t evaluations() const { return evaluations_; }

 private:
  const coverage::VisibilityKernel& kernel_;
  const AltitudeConstraints& con_;
  coverage::ReconstructionOptions options_;
  std::vector<std::vector<std::uint32_t>> sets_;
  std::vector<char> start_seen_;
  std::uint64_t evaluations_ = 0;
};

}  // namespace

ReconRefinement refine_recon_p05(const coverage::VisibilityKernel& kernel, const AltitudeConstraints& constraints,
                                 const std::vector<double>& start_z) {
  const auto t0 = std::chrono::steady_clock::now();
  const AltitudeParams& p = constraints.params();
  if (start_z.size() != constraints.size()) throw_usage_error("refine_recon_p05: the start plan needs one z per waypoint");
  coverage::ReconstructionOptions options;
  options.dmax_m = p.recon_dmax_m > 0.0 ? p.recon_dmax_m
                                        : coverage::default_reconstruction_dmax(
                                              constraints.scene(), nadir_poses(constraints, start_z), kernel.options());
  if (!(options.dmax_m > 0.0))
    throw_usage_error("`objective` recon-p05: no waypoint is above the surface, so `recon_dmax` has no default; give it");
  options.validate();

  ReconRefinement out;
  out.z = start_z;
  out.dmax_m = options.dmax_m;
  out.target = options.target;
  Scorer scorer(kernel, constraints, options);
  scorer.trace_all(out.z);
  out.before = scorer.score_traced(out.z);
  out.after = out.before;
  const double floor = out.before.coverage - p.coverage_tolerance;
  auto spent = [&] { return (p.max_seconds > 0.0 && seconds_since(t0) >= p.max_seconds) || p.budget.spent(); };

  for (int sweep = 0; sweep < p.max_sweeps && !out.stopped_at_budget; ++sweep) {
    ++out.sweeps;
    bool moved = false;
    for (std::size_t i = 0; i < constraints.size(); ++i) {
      if (spent()) {
        out.stopped_at_budget = true;
        break;
      }
      const std::vector<ZInterval> allowed = constraints.allowed(i, out.z);
      if (allowed.empty()) continue;
      std::vector<double> z = out.z;
      double best_z = out.z[i];
      ReconFigures best = out.after;
      std::vector<double> probed = {out.z[i]};
      auto probe = [&](double zi) {
        if (!inside(allowed, zi) || std::any_of(probed.begin(), probed.end(), [&](double v) { return std::abs(zi - v) < 5e-4; }))
          return;
        probed.push_back(zi);
        z[i] = zi;
        const ReconFigures f = scorer.score(z, i, false);
        if (f.coverage >= floor && f.p05 > best.p05 + kMinRise) best = f, best_z = zi;
      };
      double total = 0.0;
      for (const ZInterval& v : allowed) total += v.hi - v.lo;
      for (int k = 0; k < kCoarseProbes; ++k) probe(point_at(allowed, (k + 0.5) / kCoarseProbes));
      double step = total / kCoarseProbes / 2.0;
      for (int h = 0; h < kHalvings && step >= p.height_tolerance_m; ++h, step /= 2.0) {
        const double centre = best_z;
        probe(std::round((centre - step) * 1000.0) / 1000.0);
        probe(std::round((centre + step) * 1000.0) / 1000.0);
      }
      if (best_z != out.z[i]) {
        out.z[i] = best_z;
        scorer.score(out.z, i, true);  // make waypoint i's new set the plan's
        out.after = best;
        ++out.moves;
        moved = true;
      }
    }
    if (!moved) break;
  }
  out.evaluations = scorer.evaluations();
  out.seconds = seconds_since(t0);
  return out;
}

}  // namespace vantage::optimize
