// The clustered spiral-alternating tour.
#include "vantage/plan/tour/csa.hpp"

#include <gtest/gtest.h>

#include "vantage/core/error.hpp"
#include "vantage/core/rng.hpp"
#include "vantage/geometry/polygon.hpp"
#include "vantage/plan/lattice.hpp"
#include "vantage/plan/tour/spiral.hpp"

using namespace vantage;
using namespace vantage::plan::tour;

namespace {

// The paper's 700 × 900 m area covered by its lattice at 120 m with a 90° cone (R = 120 m).
std::vector<Vec2> paper_lattice() {
  plan::LatticeParams params;
  params.height_m = 120.0;
  params.fov_deg = 90.0;
  return plan::plan_lattice(geometry::rectangle({0, 0}, {700, 900}), params).xy;
}

// Times the label changes along the order (cyclically when closed): 0 or 2·(clusters − 1) when
// each cluster is flown in one go (closed), clusters − 1 (open).
int label_changes(const std::vector<std::size_t>& order, const std::vector<int>& label, bool closed) {
  int c = 0;
  for (std::size_t k = 0; k + 1 < order.size() || (closed && k < order.size()); ++k)
    c += label[order[k]] != label[order[(k + 1) % order.size()]];
  return c;
}

}  // namespace

TEST(Csa, NeverLongerThanSpiralOnThePaperArea) {
  const std::vector<Vec2> pts = paper_lattice();
  ASSERT_GE(pts.size(), 20u);
  const double rho = 50.0;
  const HeadedTour csa = csa_tour(pts, rho, true);
  const HeadedTour sa = spiral_tour(pts, rho, true);
  EXPECT_LE(csa.length_m, sa.length_m + 1e-9 * sa.length_m);
  EXPECT_NEAR(csa.length_m, dubins_tour_length(pts, csa, rho, true), 1e-9 * csa.length_m);
}

TEST(Csa, NeverLongerThanSpiralOnRandomSets) {
  for (std::uint64_t seed = 1; seed <= 4; ++seed) {
    Rng rng(seed);
    const std::size_t n = 15 + 8 * seed;
    std::vector<Vec2> pts;
    for (std::size_t i = 0; i < n; ++i) pts.emplace_back(rng.uniform(0, 800), rng.uniform(0, 800));
    for (bool closed : {true, false}) {
      const HeadedTour csa = csa_tour(pts, 50.0, closed);
      const HeadedTour sa = spiral_tour(pts, 50.0, closed);
      EXPECT_LE(csa.length_m, sa.length_m + 1e-9 * sa.length_m) << "seed " << seed << " closed " << closed;
    }
  }
}

TEST(Csa, RefinedHeadingsAreNeverLongerThanTheTraversalHeadingsOfItsOrder) {
  Rng rng(5);
  std::vector<Vec2> pts;
  for (int i = 0; i < 40; ++i) pts.emplace_back(rng.uniform(0, 600), rng.uniform(0, 600));
  CsaOptions o;
  o.clusters = 4;
  const HeadedTour csa = csa_tour(pts, 60.0, true, o);
  HeadedTour traversal{csa.order, traversal_headings(pts, csa.order, true), 0.0};
  EXPECT_LE(csa.length_m, dubins_tour_length(pts, traversal, 60.0, true) + 1e-9);
}

TEST(Csa, EachClusterIsFlownInOneGo) {
  // Three far-apart groups of 12 points; k-means with K = 3 and the same groups as given labels.
  Rng rng(2);
  std::vector<Vec2> pts;
  std::vector<int> group;
  const std::vector<Vec2> centres{{0, 0}, {3000, 0}, {1500, 2500}};
  for (int g = 0; g < 3; ++g)
    for (int i = 0; i < 12; ++i) {
      pts.push_back(centres[g] + Vec2(rng.uniform(-150, 150), rng.uniform(-150, 150)));
      group.push_back(10 * g + 7);  // any non-negative labels
    }
  for (bool closed : {true, false}) {
    CsaOptions by_kmeans;
    by_kmeans.clusters = 3;
    CsaOptions by_label;
    by_label.cluster_of = group;
    for (const CsaOptions& o : {by_kmeans, by_label}) {
      const HeadedTour t = csa_tour(pts, 40.0, closed, o);
      EXPECT_EQ(label_changes(t.order, group, closed), closed ? 3 : 2);
    }
  }
}

TEST(Csa, BadOptionsAreRefused) {
  const std::vector<Vec2> pts{{0, 0}, {100, 0}, {100, 100}};
  CsaOptions o;
  o.clusters = -1;
  EXPECT_THROW(csa_tour(pts, 10.0, true, o), Error);
  o = {};
  o.headings = 0;
  EXPECT_THROW(csa_tour(pts, 10.0, true, o), Error);
  o = {};
  o.cluster_of = {0, 1};
  EXPECT_THROW(csa_tour(pts, 10.0, true, o), Error);
  o.cluster_of = {0, -1, 1};
  EXPECT_THROW(csa_tour(pts, 10.0, true, o), Error);
  o = {};
  o.clusters = 4;
  try {
    csa_tour(pts, 10.0, true, o);
    ADD_FAILURE() << "K > n accepted";
  } catch (const Error& e) {
    EXPECT_STREQ(e.what(), "`clusters` must be between 1 and the number of waypoints (3)");
  }
}
