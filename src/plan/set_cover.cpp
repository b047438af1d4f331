#include "vantage/plan/set_cover.hpp"
#include "vantage/core/budget.hpp"

#include <cmath>
#include <optional>
#include <queue>

#include "vantage/core/error.hpp"

namespace vantage::plan {

void RunSets::add_set(const std::uint32_t* ids, std::size_t n) {
  for (std::size_t k = 0; k < n;) {
    const std::uint32_t b = ids[k];
    std::size_t e = k + 1;
    while (e < n && ids[e] == ids[e - 1] + 1) ++e;
    runs_.push_back({b, b + static_cast<std::uint32_t>(e - k)});
    k = e;
  }
  elements_ += n;
  offsets_.push_back(runs_.size());
}

void RunSets::add_runs(const std::vector<IdRun>& runs) {
  for (const IdRun& r : runs) {
    runs_.push_back(r);
    elements_ += r.end - r.begin;
  }
  offsets_.push_back(runs_.size());
}

void SetCoverParams::validate() const {
  if (!(target_fraction > 0.0 && target_fraction <= 1.0)) throw_usage_error("`target_coverage` must be in (0, 1]");
  if (!(min_separation_m >= 0.0) || !std::isfinite(min_separation_m))
    throw_usage_error("`separation` must be 0 or a positive number of metres");
}

std::string set_cover_status_name(SetCoverStatus status) {
  switch (status) {
    case SetCoverStatus::kReached: return "reached";
    case SetCoverStatus::kUnreachable: return "target_unreachable";
    case SetCoverStatus::kBudget: return "budget";
  }
  return "unknown";
}

namespace {

struct Entry {
  double gain;
  std::uint32_t set;
  std::uint32_t stamp;  // number of sets chosen when `gain` was computed
};

// Highest gain first, then the lowest set index: the order plain greedy would choose in.
struct Lower {
  bool operator()(const Entry& a, const Entry& b) const { return a.gain < b.gain || (a.gain == b.gain && a.set > b.set); }
};

}  // namespace

namespace {

// Weight covered by the initial cover and all sets together: the most any choice reaches.
double reachable_weight(const RunSets& sets, const std::vector<float>& weights, std::vector<std::uint8_t> reach,
                        double initial_weight) {
  double w = initial_weight;
  for (std::size_t s = 0; s < sets.sets(); ++s)
    for (const IdRun* run = sets.begin(s); run != sets.end(s); ++run)
      for (std::uint32_t e = run->begin; e < run->end; ++e)
        if (!reach[e]) reach[e] = 1, w += weights[e];
  return w;
}

// Lazy greedy over a priority queue of gains that are upper bounds (they only shrink as
// elements get covered, by submodularity).
class LazyGreedy {
 public:
  LazyGreedy(const RunSets& sets, const std::vector<float>& weights, std::vector<std::uint8_t> covered, SetCoverResult& r)
      : sets_(sets), weights_(weights), covered_(std::move(covered)), r_(r) {
    std::vector<Entry> initial;
    initial.reserve(sets.sets());
    for (std::uint32_t s = 0; s < sets.sets(); ++s) {
      const double g = gain_of(s);
      if (g > 0.0) initial.push_back({g, s, 0});
    }
    queue_ = std::priority_queue<Entry, std::vector<Entry>, Lower>(Lower{}, std::move(initial));
  }

  // The set with the largest true gain among those not `excluded` (empty: none excluded), or
  // nullopt when no set adds weight. A stale entry is re-evaluated; a fresh value that still tops
  // the queue is the true maximum.
  std::optional<Entry> pop_best(const std::vector<std::uint8_t>& excluded) {
    while (!queue_.empty()) {
      Entry top = queue_.top();
      queue_.pop();
      if (!excluded.empty() && excluded[top.set]) continue;
      const auto stamp = static_cast<std::uint32_t>(r_.chosen.size());
      if (top.stamp == stamp) return top;
      top.gain = gain_of(top.set);
      top.stamp = stamp;
      if (top.gain > 0.0) queue_.push(top);
    }
    return std::nullopt;
  }

  void take(const Entry& e) {
    for (const IdRun* run = sets_.begin(e.set); run != sets_.end(e.set); ++run)
      for (std::uint32_t x = run->begin; x < run->end; ++x) covered_[x] = 1;
    r_.covered_weight += e.gain;
    r_.chosen.push_back(e.set);
    r_.gains.push_back(e.gain);
  }

 private:
  double gain_of(std::uint32_t s) {
    double g = 0.0;
    for (const IdRun* run = sets_.begin(s); run != sets_.end(s); ++run) {
      r_.elements_scanned += run->end - run->begin;
      for (std::uint32_t e = run->begin; e < run->end; ++e)
        if (!covered_[e]) g += weights_[e];
    }
    ++r_.gain_evaluations;
    return g;
  }

  const RunSets& sets_;
  const std::vector<float>& weights_;
  std::vector<std::uint8_t> covered_;
  SetCoverResult& r_;
  std::priority_queue<Entry, std::vector<Entry>, Lower> queue_;
};

}  // namespace

SetCoverResult greedy_set_cover(const RunSets& sets, const std::vector<float>& weights, const SetCoverParams& params,
                                const std::vector<std::uint8_t>& initially_covered, const std::vector<Vec3>& positions) {
  params.validate();
  const std::size_t n = weights.size(), m = sets.sets();
  if (!initially_covered.empty() && initially_covered.size() != n)
    throw Error(ErrorCategory::kInternal, "set cover: initial cover and weights differ in size");
  if (params.min_separation_m > 0.0 && positions.size() != m)
    throw Error(ErrorCategory::kInternal, "set cover: separation needs one position per set");
  std::vector<std::uint8_t> covered = initially_covered.empty() ? std::vector<std::uint8_t>(n, 0) : initially_covered;
  SetCoverResult r;
  for (std::size_t e = 0; e < n; ++e) {
    r.total_weight += weights[e];
    if (covered[e]) r.covered_weight += weights[e];
  }
  r.initial_fraction = r.coverage();
  const double reach = reachable_weight(sets, weights, covered, r.covered_weight);
  r.reachable_fraction = r.total_weight > 0.0 ? reach / r.total_weight : 0.0;
  const double goal = params.target_fraction * r.total_weight;
  LazyGreedy greedy(sets, weights, std::move(covered), r);
  // C1: sets within the separation of a chosen one are left out.
  std::vector<std::uint8_t> excluded(params.min_separation_m > 0.0 ? m : 0, 0);
  const double sep2 = params.min_separation_m * params.min_separation_m;

  // Relative slack so that a target met up to rounding (e.g. 0.99 of a sum of floats) counts.
  const double slack = 1e-12 * r.total_weight;
  while (r.covered_weight + slack < goal) {
    // --max-seconds: the best set so far, with its status (one clock read per chosen set).
    if (r.chosen.size() >= params.max_sets || (!r.chosen.empty() && params.budget.spent())) {
      r.status = SetCoverStatus::kBudget;
      return r;
    }
    const std::optional<Entry> best = greedy.pop_best(excluded);
    if (!best) {
      r.status = SetCoverStatus::kUnreachable;
      return r;
    }
    greedy.take(*best);
    if (!excluded.empty()) {
      const Vec3& p = positions[best->set];
      for (std::size_t s = 0; s < m; ++s)
        if ((positions[s] - p).squaredNorm() < sep2) excluded[s] = 1;
    }
  }
  r.status = SetCoverStatus::kReached;
  return r;
}

}  // namespace vantage::plan
