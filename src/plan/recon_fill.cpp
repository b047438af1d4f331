#include "vantage/plan/recon_fill.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <queue>

#include "vantage/core/error.hpp"
#include "vantage/core/parallel.hpp"

namespace vantage::plan {

namespace {

// Headings of an oblique candidate: the four sides a facade can face.
constexpr double kObliqueHeadingsDeg[] = {0.0, 90.0, 180.0, 270.0};

// One view of a sample, as the pair term needs it.
struct ViewTerm {
  Vec3 d;             // unit, sample -> camera
  double range_term;  // 1 − l/d_max
  double cos_theta;   // incidence cosine (0 when facing away)
};

double sigmoid(double x, double x0, double k) { return 1.0 / (1.0 + std::exp(-k * (x - x0))); }

// The pair term of coverage/reconstruction.hpp, evaluated directly (not tabulated).
double pair_term(const coverage::ReconstructionConstants& k, const ViewTerm& a, const ViewTerm& b) {
  const double alpha = std::acos(std::clamp(a.d.dot(b.d), -1.0, 1.0));
  return sigmoid(alpha, k.alpha0_rad, k.k0) * std::min(a.range_term, b.range_term) * (1.0 - sigmoid(alpha, k.alpha1_rad, k.k1)) *
         std::min(a.cos_theta, b.cos_theta);
}

// The view of sample s from camera position c, false beyond d_max (the accumulator's test).
bool view_of(const coverage::Target& t, std::size_t s, const Vec3& c, double dmax, ViewTerm& v) {
  const Vec3 p(t.x[s], t.y[s], t.z[s]);
  const double l = (c - p).norm();
  if (!(l < dmax) || !(l > 0.0)) return false;
  v.d = (c - p) / l;
  v.range_term = 1.0 - l / dmax;
  v.cos_theta = std::max(0.0, v.d.dot(Vec3(t.nx_[s], t.ny_[s], t.nz_[s]).normalized()));
  return true;
}

// A candidate's worth now: the area it lifts over the q target, then (ties, and when no single
// camera lifts any: a sample seen by nobody needs two) the area-weighted progress towards it.
struct Gain {
  double crossing = 0.0, progress = 0.0;
  bool operator<(const Gain& o) const { return crossing != o.crossing ? crossing < o.crossing : progress < o.progress; }
  bool positive() const { return crossing > 0.0 || progress > 0.0; }
};

struct Greedy {
  const coverage::Target& t;
  const ReconFillParams& p;
  std::vector<double> q;                     // per sample
  std::vector<char> open;                    // q below the target and some candidate sees it
  std::vector<std::vector<ViewTerm>> views;  // the views of open samples
  std::vector<camera::Pose> poses;           // candidate poses
  std::vector<std::uint64_t> offsets;        // CSR over candidates: their open samples
  std::vector<std::uint32_t> ids;
  std::vector<char> taken;

  Gain gain(std::size_t c) const {
    Gain g;
    const double target = p.recon.target;
    for (std::uint64_t k = offsets[c]; k < offsets[c + 1]; ++k) {
      const std::uint32_t s = ids[k];
      if (!open[s]) continue;
      ViewTerm v;
      if (!view_of(t, s, poses[c].position, p.recon.dmax_m, v)) continue;
      double dq = 0.0;
      for (const ViewTerm& w : views[s]) dq += pair_term(p.recon.constants, v, w);
      const double a = t.area_m2[s];
      if (q[s] + dq >= target) g.crossing += a;
      g.progress += a * (std::min(q[s] + dq, target) - q[s]) / target;
    }
    return g;
  }

  // Adds candidate c: its views join its samples', their q grow. Returns the area lifted.
  double add(std::size_t c) {
    taken[c] = 1;
    double lifted = 0.0;
    for (std::uint64_t k = offsets[c]; k < offsets[c + 1]; ++k) {
      const std::uint32_t s = ids[k];
      if (!open[s]) continue;
      ViewTerm v;
      if (!view_of(t, s, poses[c].position, p.recon.dmax_m, v)) continue;
      for (const ViewTerm& w : views[s]) q[s] += pair_term(p.recon.constants, v, w);
      views[s].push_back(v);
      if (q[s] >= p.recon.target) {
        open[s] = 0, lifted += t.area_m2[s];
        std::vector<ViewTerm>().swap(views[s]);
      }
    }
    return lifted;
  }
};

std::vector<camera::Pose> candidate_poses(const std::vector<Vec3>& positions, const std::vector<double>& pitches_deg) {
  std::vector<camera::Pose> out;
  for (const Vec3& x : positions)
    for (const double a : pitches_deg) {
      if (a == 0.0) {
        out.push_back({x, {0.0, -90.0, 0.0}});
        continue;
      }
      for (const double yaw : kObliqueHeadingsDeg) out.push_back({x, {yaw, a - 90.0, 0.0}});
    }
  return out;
}

}  // namespace

void ReconFillParams::validate(bool frustum) const {
  candidates.validate();
  recon.validate();
  if (pitch_candidates_deg.empty()) throw_usage_error("`pitch_candidates` needs at least one angle");
  for (const double a : pitch_candidates_deg) {
    if (!(a >= 0.0 && a < 90.0))
      throw_usage_error(fmt::format("`pitch_candidates`: {} is not an angle off nadir in [0, 90) degrees", a));
    if (a != 0.0 && !frustum)
      throw_usage_error("`pitch_candidates` above 0 (oblique) need a frustum camera: the cone looks straight down");
  }
  if (!(target_share > 0.0 && target_share <= 1.0)) throw_usage_error("`target_coverage` must be in (0, 1]");
}

std::string recon_fill_status_name(ReconFillStatus s) {
  switch (s) {
    case ReconFillStatus::kReached: return "reached";
    case ReconFillStatus::kCandidatesExhausted: return "candidates_exhausted";
    case ReconFillStatus::kMaxAdded: return "max_added";
    case ReconFillStatus::kStoppedAtBudget: return "stopped_at_budget";
  }
  return "reached";
}

ReconFillResult plan_recon_fill(const coverage::VisibilityKernel& kernel, const scene::Scene& scene,
                                const geometry::MultiPolygon& area, const std::vector<camera::Pose>& plan,
                                const ReconFillParams& params) {
  params.validate(kernel.options().frustum.has_value());
  const coverage::Target& t = kernel.target();
  const std::size_t ns = t.size();
  Greedy g{t, params, {}, {}, {}, {}, {}, {}, {}};
  ReconFillResult r;
  // The plan's q per sample (every pair), from its traced visible sets transposed.
  const coverage::VisibleSets sets = kernel.visible_sets(plan);
  std::vector<std::vector<std::uint32_t>> cams_of(ns);
  for (std::uint32_t c = 0; c < plan.size(); ++c)
    for (std::uint64_t k = sets.offsets[c]; k < sets.offsets[c + 1]; ++k) cams_of[sets.ids[k]].push_back(c);
  g.q.assign(ns, 0.0);
  g.views.resize(ns);
  std::vector<char> below(ns, 0);
  double total = 0.0, at_target = 0.0;
  parallel_for(ns, 4096, [&](std::size_t b, std::size_t e) {
    for (std::size_t s = b; s < e; ++s) {
      std::vector<ViewTerm> vs;
      for (const std::uint32_t c : cams_of[s]) {
        ViewTerm v;
        if (view_of(t, s, plan[c].position, params.recon.dmax_m, v)) vs.push_back(v);
      }
      double qs = 0.0;
      for (std::size_t i = 0; i < vs.size(); ++i)
        for (std::size_t j = i + 1; j < vs.size(); ++j) qs += pair_term(params.recon.constants, vs[i], vs[j]);
      g.q[s] = qs;
      below[s] = qs < params.recon.target ? 1 : 0;
      if (below[s]) g.views[s] = std::move(vs);
    }
  });
  std::vector<std::vector<std::uint32_t>>().swap(cams_of);
  for (std::size_t s = 0; s < ns; ++s) {
    total += t.area_m2[s];
    if (!below[s]) at_target += t.area_m2[s];
  }
  r.share_before = total > 0.0 ? at_target / total : 0.0;
  r.share_after = r.share_before;
  if (r.share_before >= params.target_share) return r;
  // Candidates traced once; each keeps the samples below the target it sees within d_max.
  const CandidateSet cs = make_candidates(scene, area, params.candidates);
  g.poses = candidate_poses(cs.positions, params.pitch_candidates_deg);
  r.candidates = g.poses.size();
  std::vector<std::vector<std::uint32_t>> seen(g.poses.size());
  const double dmax2 = params.recon.dmax_m * params.recon.dmax_m;
  parallel_for(g.poses.size(), 8, [&](std::size_t b, std::size_t e) {
    std::vector<std::uint32_t> all;
    for (std::size_t c = b; c < e; ++c) {
      params.budget.check("the reconstructability candidates' visible sets");
      all.clear();
      kernel.visible_samples(g.poses[c], all);
      for (const std::uint32_t s : all)
        if (below[s] && (Vec3(t.x[s], t.y[s], t.z[s]) - g.poses[c].position).squaredNorm() < dmax2) seen[c].push_back(s);
    }
  });
  g.offsets.assign(g.poses.size() + 1, 0);
  for (std::size_t c = 0; c < seen.size(); ++c) g.offsets[c + 1] = g.offsets[c] + seen[c].size();
  g.ids.reserve(g.offsets.back());
  g.open.assign(ns, 0);
  for (auto& v : seen) {
    for (const std::uint32_t s : v) g.open[s] = 1;
    g.ids.insert(g.ids.end(), v.begin(), v.end());
    std::vector<std::uint32_t>().swap(v);
  }
  g.taken.assign(g.poses.size(), 0);
  // Lazy greedy (CELF): a candidate's gain is re-measured when it comes to the top after an
  // addition. Gains are not submodular here (a camera that adds a view can make a later one's
  // pairs worth more), so a stale gain is no bound: when the top is worth nothing, every gain is
  // measured afresh before the greedy gives up.
  const auto evaluate_all = [&] {
    std::vector<Gain> gains(g.poses.size());
    parallel_for(g.poses.size(), 16, [&](std::size_t b, std::size_t e) {
      for (std::size_t c = b; c < e; ++c)
        if (!g.taken[c]) gains[c] = g.gain(c);
    });
    r.rounds += g.poses.size();
    return gains;
  };
  struct Entry {
    Gain gain;
    std::size_t c, version;
    bool operator<(const Entry& o) const { return gain < o.gain || (!(o.gain < gain) && c > o.c); }
  };
  std::priority_queue<Entry> heap;
  const auto refill = [&](std::size_t version) {
    heap = {};
    const auto gains = evaluate_all();
    for (std::size_t c = 0; c < gains.size(); ++c)
      if (!g.taken[c] && gains[c].positive()) heap.push({gains[c], c, version});
  };
  std::size_t version = 0;
  refill(version);
  r.status = ReconFillStatus::kCandidatesExhausted;
  bool fresh_refill = true;
  while (true) {
    if (at_target / total >= params.target_share) {
      r.status = ReconFillStatus::kReached;
      break;
    }
    if (params.max_added > 0 && r.added.size() >= params.max_added) {
      r.status = ReconFillStatus::kMaxAdded;
      break;
    }
    if (params.budget.spent()) {
      r.status = ReconFillStatus::kStoppedAtBudget;
      break;
    }
    if (heap.empty()) {
      if (fresh_refill) break;  // measured afresh and nothing is worth anything
      refill(version);
      fresh_refill = true;
      continue;
    }
    Entry top = heap.top();
    heap.pop();
    if (top.version != version) {
      top.gain = g.gain(top.c), top.version = version;
      ++r.rounds;
      if (top.gain.positive()) heap.push(top);
      continue;
    }
    at_target += g.add(top.c);
    r.added.push_back(g.poses[top.c]);
    ++version;
    fresh_refill = false;
  }
  r.share_after = total > 0.0 ? at_target / total : 0.0;
  return r;
}

}  // namespace vantage::plan
