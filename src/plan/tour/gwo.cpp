#include "vantage/plan/tour/gwo.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <numeric>

#include "tour_input.hpp"
#include "vantage/core/budget.hpp"
#include "vantage/core/error.hpp"
#include "vantage/core/rng.hpp"
#include "vantage/plan/tour/etsp.hpp"

namespace vantage::plan::tour {

namespace {

// The time bound of the header, the same as the GA's: Dubins legs over the whole run.
constexpr double kMaxLegEvaluations = 1e7;
// a falls from this to 0 over the iterations (the original paper's schedule).
constexpr double kA0 = 2.0;

struct Wolf {
  std::vector<double> key;    // random keys: the order sorts the points by key
  std::vector<double> theta;  // heading of each point, indexed by point
  double length = INFINITY;
};

class Gwo {
 public:
  Gwo(const std::vector<Vec2>& pts, double rho, bool closed, const GwoOptions& o)
      : pts_(pts), rho_(rho), closed_(closed), o_(o), rng_(o.seed) {}

  HeadedTour run() {
    const std::size_t n = pts_.size(), pop = std::size_t(o_.population);
    std::vector<Wolf> pack;
    pack.push_back(seed_wolf());
    while (pack.size() < pop) pack.push_back(random_wolf());
    std::array<Wolf, 3> lead;  // α, β, δ: the three best positions seen
    for (Wolf& w : pack) evaluate(w), offer(lead, w);
    const long cap = long(kMaxLegEvaluations / (double(pop) * double(n)));
    const long iterations = std::min<long>(o_.iterations, std::max<long>(cap, 1));
    for (long it = 0; it < iterations && !o_.budget.spent(); ++it) {  // --max-seconds: α so far
      const double a = kA0 * (1.0 - double(it) / double(std::max<long>(iterations, 1)));
      for (Wolf& w : pack) {
        move(w.key, lead, &Wolf::key, a);
        move(w.theta, lead, &Wolf::theta, a);
        for (double& k : w.key) k = std::clamp(k, 0.0, 1.0);
        evaluate(w);
      }
      for (const Wolf& w : pack) offer(lead, w);
    }
    return to_tour(lead[0]);
  }

 private:
  // The three best distinct positions so far, best first.
  static void offer(std::array<Wolf, 3>& lead, const Wolf& w) {
    for (std::size_t r = 0; r < lead.size(); ++r) {
      if (w.length == lead[r].length && w.key == lead[r].key) return;
      if (w.length < lead[r].length) {
        for (std::size_t s = lead.size() - 1; s > r; --s) lead[s] = lead[s - 1];
        lead[r] = w;
        return;
      }
    }
  }

  // Eq. 3.1–3.7 of Mirjalili et al. per coordinate, towards α, β and δ.
  void move(std::vector<double>& x, const std::array<Wolf, 3>& lead, std::vector<double> Wolf::*part, double a) {
    for (std::size_t d = 0; d < x.size(); ++d) {
      double sum = 0.0;
      for (const Wolf& l : lead) {
        const double leader = (l.*part)[d];
        const double A = a * (2.0 * rng_.uniform01() - 1.0), C = 2.0 * rng_.uniform01();
        sum += leader - A * std::abs(C * leader - x[d]);
      }
      x[d] = sum / 3.0;
    }
  }

  std::vector<std::size_t> order_of(const Wolf& w) const {
    std::vector<std::size_t> order(pts_.size());
    std::iota(order.begin(), order.end(), 0);
    std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return w.key[a] < w.key[b]; });
    return order;
  }

  Wolf seed_wolf() const {
    EtspOptions eo;
    eo.closed = closed_;
    eo.seed = o_.seed;
    eo.budget = o_.budget;
    const HeadedTour aa = alternating_headings(pts_, etsp_tour(pts_, eo).order, rho_, closed_);
    Wolf w;
    w.key.resize(pts_.size());
    w.theta.resize(pts_.size());
    for (std::size_t k = 0; k < aa.order.size(); ++k) {
      w.key[aa.order[k]] = (double(k) + 0.5) / double(aa.order.size());
      w.theta[aa.order[k]] = aa.theta[k];
    }
    return w;
  }

  Wolf random_wolf() {
    Wolf w;
    for (std::size_t k = 0; k < pts_.size(); ++k) w.key.push_back(rng_.uniform01()), w.theta.push_back(rng_.uniform(0, 2 * M_PI));
    return w;
  }

  void evaluate(Wolf& w) const {
    const std::vector<std::size_t> order = order_of(w);
    const std::size_t n = order.size();
    double len = 0.0;
    for (std::size_t k = 0; k + 1 < n || (closed_ && k < n); ++k) {
      const std::size_t a = order[k], b = order[(k + 1) % n];
      len += dubins_length({pts_[a].x(), pts_[a].y(), w.theta[a]}, {pts_[b].x(), pts_[b].y(), w.theta[b]}, rho_);
    }
    w.length = len;
  }

  HeadedTour to_tour(const Wolf& w) const {
    HeadedTour t;
    t.order = order_of(w);
    if (closed_) std::rotate(t.order.begin(), std::find(t.order.begin(), t.order.end(), 0), t.order.end());
    for (std::size_t p : t.order) t.theta.push_back(std::remainder(w.theta[p], 2.0 * M_PI));
    t.length_m = dubins_tour_length(pts_, t, rho_, closed_);
    return t;
  }

  const std::vector<Vec2>& pts_;
  double rho_;
  bool closed_;
  const GwoOptions& o_;
  Rng rng_;
};

}  // namespace

void GwoOptions::validate() const {
  if (population < 4) throw_usage_error("`gwo_population` must be at least 4");
  if (iterations < 0) throw_usage_error("`gwo_iterations` must be 0 or more");
}

HeadedTour gwo_tour(const std::vector<Vec2>& points, double turn_radius_m, bool closed, const GwoOptions& options) {
  options.validate();
  detail::check_tour_input(points, turn_radius_m);
  return Gwo(points, turn_radius_m, closed, options).run();
}

}  // namespace vantage::plan::tour
