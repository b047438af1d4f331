// The genetic-algorithm baseline over order and headings.
#include "vantage/plan/tour/ga.hpp"

#include <gtest/gtest.h>

#include "vantage/core/error.hpp"
#include "vantage/core/rng.hpp"
#include "vantage/plan/tour/etsp.hpp"

using namespace vantage;
using namespace vantage::plan::tour;

namespace {

std::vector<Vec2> random_points(std::size_t n, std::uint64_t seed) {
  Rng rng(seed);
  std::vector<Vec2> pts;
  for (std::size_t i = 0; i < n; ++i) pts.emplace_back(rng.uniform(0, 1000), rng.uniform(0, 1000));
  return pts;
}

GaOptions small() {
  GaOptions o;
  o.population = 30;
  o.generations = 80;
  return o;
}

}  // namespace

TEST(Ga, NeverLongerThanItsEtspAlternatingSeedIndividual) {
  for (bool closed : {true, false}) {
    const auto pts = random_points(40, 9);
    const HeadedTour ga = ga_tour(pts, 50.0, closed, small());
    EtspOptions eo;
    eo.closed = closed;
    const HeadedTour seed = alternating_headings(pts, etsp_tour(pts, eo).order, 50.0, closed);
    EXPECT_LE(ga.length_m, seed.length_m * (1 + 1e-12)) << "closed " << closed;
    EXPECT_NEAR(ga.length_m, dubins_tour_length(pts, ga, 50.0, closed), 1e-9 * ga.length_m);
    if (closed) {
      EXPECT_EQ(ga.order.front(), 0u);
    }
  }
}

TEST(Ga, SearchImprovesOnAPoorSeed) {
  // With ρ large against the spacing, every other leg of the alternating seed being straight
  // forces loops: the crossover and mutations must find a clearly shorter tour.
  const auto pts = random_points(12, 4);
  const HeadedTour ga = ga_tour(pts, 300.0, true, small());
  const HeadedTour seed = alternating_headings(pts, etsp_tour(pts).order, 300.0, true);
  EXPECT_LT(ga.length_m, 0.95 * seed.length_m);
}

TEST(Ga, SameSeedSameTour) {
  const auto pts = random_points(25, 3);
  const HeadedTour a = ga_tour(pts, 40.0, true, small());
  const HeadedTour b = ga_tour(pts, 40.0, true, small());
  EXPECT_EQ(a.order, b.order);
  EXPECT_EQ(a.theta, b.theta);
  EXPECT_EQ(a.length_m, b.length_m);
}

TEST(Ga, BadOptionsAreRefused) {
  const auto pts = random_points(5, 1);
  GaOptions o;
  o.population = 1;
  EXPECT_THROW(ga_tour(pts, 10.0, true, o), Error);
  o = {};
  o.generations = -1;
  EXPECT_THROW(ga_tour(pts, 10.0, true, o), Error);
  o = {};
  o.headings = 0;
  EXPECT_THROW(ga_tour(pts, 10.0, true, o), Error);
}
