// What every tour construction method promises: a permutation of the points, a heading per
// point, the reported length equal to the Dubins legs recomputed, and the same bad input refused.
#include <gtest/gtest.h>

#include <algorithm>
#include <functional>
#include <numeric>
#include <string>

#include "vantage/core/error.hpp"
#include "vantage/core/rng.hpp"
#include "vantage/plan/tour/csa.hpp"
#include "vantage/plan/tour/etsp.hpp"
#include "vantage/plan/tour/ga.hpp"
#include "vantage/plan/tour/gwo.hpp"
#include "vantage/plan/tour/spiral.hpp"

using namespace vantage;
using namespace vantage::plan::tour;

namespace {

using Method = std::function<HeadedTour(const std::vector<Vec2>&, double, bool)>;

std::vector<std::pair<std::string, Method>> methods() {
  GaOptions ga;
  ga.population = 20;
  ga.generations = 30;
  GwoOptions gwo;
  gwo.population = 12;
  gwo.iterations = 30;
  return {{"spiral", [](const auto& p, double r, bool c) { return spiral_tour(p, r, c); }},
          {"csa", [](const auto& p, double r, bool c) { return csa_tour(p, r, c, {}); }},
          {"ga", [ga](const auto& p, double r, bool c) { return ga_tour(p, r, c, ga); }},
          {"gwo", [gwo](const auto& p, double r, bool c) { return gwo_tour(p, r, c, gwo); }}};
}

}  // namespace

TEST(TourMethods, OrderIsAPermutationAndLengthIsItsDubinsLength) {
  Rng rng(21);
  std::vector<Vec2> pts;
  for (int i = 0; i < 30; ++i) pts.emplace_back(rng.uniform(0, 500), rng.uniform(0, 500));
  pts.push_back(pts[3]);                                       // a duplicate
  for (int i = 0; i < 4; ++i) pts.emplace_back(100 * i, 250);  // collinear points
  const std::size_t n = pts.size();
  for (const auto& [name, method] : methods())
    for (bool closed : {true, false})
      for (double rho : {5.0, 80.0}) {
        const HeadedTour t = method(pts, rho, closed);
        std::vector<std::size_t> sorted = t.order;
        std::sort(sorted.begin(), sorted.end());
        std::vector<std::size_t> all(n);
        std::iota(all.begin(), all.end(), 0);
        EXPECT_EQ(sorted, all) << name;
        EXPECT_EQ(t.theta.size(), n) << name;
        EXPECT_NEAR(t.length_m, dubins_tour_length(pts, t, rho, closed), 1e-9 * t.length_m) << name;
      }
  // Two points: the smallest tour.
  const std::vector<Vec2> two{{0, 0}, {100, 0}};
  for (const auto& [name, method] : methods()) EXPECT_EQ(method(two, 10.0, true).order.size(), 2u) << name;
}

// The two population searches (GA, GWO) start with the ETSP order under alternating headings and
// keep their best: never longer than that seed.
TEST(TourMethods, PopulationSearchesNeverLongerThanTheirEtspAlternatingSeed) {
  Rng rng(9);
  std::vector<Vec2> pts;
  for (int i = 0; i < 40; ++i) pts.emplace_back(rng.uniform(0, 1000), rng.uniform(0, 1000));
  GaOptions ga;
  ga.population = 30;
  ga.generations = 80;
  GwoOptions gwo;
  gwo.population = 20;
  gwo.iterations = 60;
  for (bool closed : {true, false}) {
    EtspOptions eo;
    eo.closed = closed;
    const HeadedTour seed = alternating_headings(pts, etsp_tour(pts, eo).order, 50.0, closed);
    for (const HeadedTour& t : {ga_tour(pts, 50.0, closed, ga), gwo_tour(pts, 50.0, closed, gwo)}) {
      EXPECT_LE(t.length_m, seed.length_m * (1 + 1e-12)) << "closed " << closed;
      EXPECT_NEAR(t.length_m, dubins_tour_length(pts, t, 50.0, closed), 1e-9 * t.length_m);
      if (closed) {
        EXPECT_EQ(t.order.front(), 0u);
      }
    }
  }
}

TEST(TourMethods, BadInputIsRefusedNamingTheWaypoint) {
  const std::vector<Vec2> good{{0, 0}, {100, 0}, {100, 100}, {0, 100}};
  std::vector<Vec2> nan_third = good;
  nan_third[2].y() = std::nan("");
  for (const auto& [name, method] : methods()) {
    for (double rho : {0.0, -1.0, std::nan("")}) {
      try {
        method(good, rho, true);
        ADD_FAILURE() << name << " accepted rho " << rho;
      } catch (const Error& e) {
        EXPECT_EQ(e.category(), ErrorCategory::kUsage) << name;
        EXPECT_NE(std::string(e.what()).find("`turn_radius`"), std::string::npos) << name;
      }
    }
    EXPECT_THROW(method({{0, 0}}, 10.0, true), Error) << name;
    EXPECT_THROW(method({}, 10.0, false), Error) << name;
    try {
      method(nan_third, 10.0, true);
      ADD_FAILURE() << name << " accepted a NaN";
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find("waypoint 3"), std::string::npos) << name << ": " << e.what();
    }
  }
}
