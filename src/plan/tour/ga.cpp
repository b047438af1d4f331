#include "vantage/plan/tour/ga.hpp"
#include "vantage/core/budget.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "tour_input.hpp"
#include "vantage/core/error.hpp"
#include "vantage/core/rng.hpp"
#include "vantage/plan/tour/etsp.hpp"

namespace vantage::plan::tour {

namespace {

// The time bound of the header: Dubins legs evaluated over the whole run.
constexpr double kMaxLegEvaluations = 1e7;
constexpr std::size_t kElite = 2;       // best individuals copied unchanged
constexpr std::size_t kTournament = 2;  // binary tournament: mild selection pressure
constexpr double kCrossoverRate = 0.9;  // else the child is a copy of its first parent
constexpr double kReversalRate = 0.3;   // mutation probabilities per child
constexpr double kSwapRate = 0.2;
constexpr double kHeadingRate = 0.5;

struct Individual {
  std::vector<std::size_t> perm;  // flight order
  std::vector<double> theta;      // heading of each point, indexed by point (not by position)
  double length = 0.0;
};

class Ga {
 public:
  Ga(const std::vector<Vec2>& pts, double rho, bool closed, const GaOptions& o)
      : pts_(pts), rho_(rho), closed_(closed), o_(o), rng_(o.seed) {}

  HeadedTour run() {
    const std::size_t n = pts_.size(), pop = static_cast<std::size_t>(o_.population);
    std::vector<Individual> cur;
    cur.push_back(seed_individual());
    while (cur.size() < pop) cur.push_back(random_individual());
    for (Individual& ind : cur) evaluate(ind);
    const long cap = static_cast<long>(kMaxLegEvaluations / (static_cast<double>(pop) * static_cast<double>(n)));
    const long generations = std::min<long>(o_.generations, std::max<long>(cap, 1));
    std::vector<Individual> next;
    for (long g = 0; g < generations && !o_.budget.spent(); ++g) {  // --max-seconds: the best so far
      sort(cur);
      next.assign(cur.begin(), cur.begin() + static_cast<long>(std::min(kElite, pop)));
      while (next.size() < pop) {
        const Individual& a = cur[tournament(cur)];
        const Individual& b = cur[tournament(cur)];
        Individual child = rng_.uniform01() < kCrossoverRate ? crossover(a, b) : a;
        mutate(child);
        evaluate(child);
        next.push_back(std::move(child));
      }
      cur.swap(next);
    }
    sort(cur);
    return to_tour(cur.front());
  }

 private:
  void sort(std::vector<Individual>& v) const {
    std::stable_sort(v.begin(), v.end(), [](const Individual& a, const Individual& b) { return a.length < b.length; });
  }

  double direction(std::size_t a, std::size_t b) const {
    return std::atan2(pts_[b].y() - pts_[a].y(), pts_[b].x() - pts_[a].x());
  }

  Individual seed_individual() const {
    EtspOptions eo;
    eo.closed = closed_;
    eo.seed = o_.seed;
    eo.budget = o_.budget;
    const HeadedTour aa = alternating_headings(pts_, etsp_tour(pts_, eo).order, rho_, closed_);
    Individual ind;
    ind.perm = aa.order;
    ind.theta.resize(pts_.size());
    for (std::size_t k = 0; k < aa.order.size(); ++k) ind.theta[aa.order[k]] = aa.theta[k];
    return ind;
  }

  double random_heading() {
    return 2.0 * M_PI * static_cast<double>(rng_.below(static_cast<std::size_t>(o_.headings))) / o_.headings;
  }

  Individual random_individual() {
    Individual ind;
    ind.perm.resize(pts_.size());
    std::iota(ind.perm.begin(), ind.perm.end(), 0);
    for (std::size_t i = ind.perm.size(); i > 1; --i) std::swap(ind.perm[i - 1], ind.perm[rng_.below(i)]);
    ind.theta.resize(pts_.size());
    for (double& t : ind.theta) t = random_heading();
    return ind;
  }

  void evaluate(Individual& ind) const {
    const std::size_t n = ind.perm.size();
    double len = 0.0;
    for (std::size_t k = 0; k + 1 < n || (closed_ && k < n); ++k) {
      const std::size_t a = ind.perm[k], b = ind.perm[(k + 1) % n];
      len += dubins_length({pts_[a].x(), pts_[a].y(), ind.theta[a]}, {pts_[b].x(), pts_[b].y(), ind.theta[b]}, rho_);
    }
    ind.length = len;
  }

  std::size_t tournament(const std::vector<Individual>& v) {
    std::size_t best = rng_.below(v.size());
    for (std::size_t t = 1; t < kTournament; ++t) {
      const std::size_t c = rng_.below(v.size());
      if (v[c].length < v[best].length) best = c;
    }
    return best;
  }

  // OX (Davis 1985): the child keeps a's slice [i, j] in place and fills the other positions, from
  // j + 1 on, with b's points in b's order from j + 1 on, skipping those already taken.
  Individual crossover(const Individual& a, const Individual& b) {
    const std::size_t n = a.perm.size();
    std::size_t i = rng_.below(n), j = rng_.below(n);
    if (i > j) std::swap(i, j);
    Individual child;
    child.perm.assign(n, 0);
    std::vector<char> taken(n, 0);
    for (std::size_t k = i; k <= j; ++k) child.perm[k] = a.perm[k], taken[a.perm[k]] = 1;
    std::size_t w = (j + 1) % n;
    for (std::size_t s = 0; s < n; ++s) {
      const std::size_t p = b.perm[(j + 1 + s) % n];
      if (taken[p]) continue;
      child.perm[w] = p;
      w = (w + 1) % n;
    }
    child.theta.resize(n);
    for (std::size_t p = 0; p < n; ++p) child.theta[p] = (rng_.next_u64() & 1u) ? a.theta[p] : b.theta[p];
    return child;
  }

  void mutate(Individual& ind) {
    const std::size_t n = ind.perm.size();
    if (rng_.uniform01() < kReversalRate) {
      std::size_t i = rng_.below(n), j = rng_.below(n);
      if (i > j) std::swap(i, j);
      std::reverse(ind.perm.begin() + static_cast<long>(i), ind.perm.begin() + static_cast<long>(j) + 1);
    }
    if (rng_.uniform01() < kSwapRate) std::swap(ind.perm[rng_.below(n)], ind.perm[rng_.below(n)]);
    if (rng_.uniform01() < kHeadingRate) {
      const std::size_t k = rng_.below(n);
      const std::size_t p = ind.perm[k];
      // A uniform value, or along the leg to the successor or from the predecessor (where the
      // alternating algorithm puts headings).
      switch (rng_.below(3)) {
        case 0: ind.theta[p] = random_heading(); break;
        case 1: ind.theta[p] = direction(p, ind.perm[(k + 1) % n]); break;
        default: ind.theta[p] = direction(ind.perm[(k + n - 1) % n], p); break;
      }
    }
  }

  HeadedTour to_tour(const Individual& ind) const {
    HeadedTour t;
    t.order = ind.perm;
    if (closed_) std::rotate(t.order.begin(), std::find(t.order.begin(), t.order.end(), 0), t.order.end());
    for (std::size_t p : t.order) t.theta.push_back(ind.theta[p]);
    t.length_m = dubins_tour_length(pts_, t, rho_, closed_);
    return t;
  }

  const std::vector<Vec2>& pts_;
  double rho_;
  bool closed_;
  const GaOptions& o_;
  Rng rng_;
};

}  // namespace

void GaOptions::validate() const {
  if (population < 2) throw_usage_error("`population` must be at least 2");
  if (generations < 0) throw_usage_error("`generations` must not be negative");
  if (headings < 1) throw_usage_error("`headings` must be at least 1");
}

HeadedTour ga_tour(const std::vector<Vec2>& points, double turn_radius_m, bool closed, const GaOptions& options) {
  options.validate();
  detail::check_tour_input(points, turn_radius_m);
  return Ga(points, turn_radius_m, closed, options).run();
}

}  // namespace vantage::plan::tour
