// Fixed-wing fleets grown one aircraft at a time (issue 35): on the test scenes, K + 1 aircraft
// are never slower than K (the longest loop, which sets the time until every waypoint is passed,
// never gets longer), and every waypoint is still flown exactly once.
#include <gtest/gtest.h>

#include <algorithm>
#include <string>
#include <vector>

#include "vantage/core/rng.hpp"
#include "vantage/plan/fleet/fleet_plans.hpp"

using namespace vantage;
namespace tour = vantage::plan::tour;
namespace fleet = vantage::plan::fleet;

namespace {

double longest_m(const std::vector<tour::PlannedTour>& tours) {
  double m = 0.0;
  for (const auto& t : tours) m = std::max(m, t.tour.length_m());
  return m;
}

struct Scene {
  std::string name;
  std::vector<Vec2> points;
  std::vector<int> labels;  // empty: k-means clusters
};

std::vector<Scene> scenes() {
  std::vector<Scene> out;
  Rng rng(3);
  Scene uniform{"uniform 60 in 2 km", {}, {}};
  for (int k = 0; k < 60; ++k) uniform.points.emplace_back(rng.uniform(0, 2000), rng.uniform(0, 2000));
  out.push_back(uniform);
  Scene blobs{"three areas", {}, {}};
  const Vec2 centres[] = {{0, 0}, {3000, 0}, {0, 3000}};
  for (int b = 0; b < 3; ++b)
    for (int k = 0; k < 12 - 3 * b; ++k) {
      blobs.points.push_back(centres[b] + Vec2(rng.uniform(-400, 400), rng.uniform(-400, 400)));
      blobs.labels.push_back(b);
    }
  out.push_back(blobs);
  Scene grid{"lattice 6 x 5", {}, {}};
  for (int j = 0; j < 5; ++j)
    for (int i = 0; i < 6; ++i) grid.points.emplace_back(173.2 * i + (j % 2) * 86.6, 150.0 * j);
  out.push_back(grid);
  return out;
}

}  // namespace

TEST(FleetTours, AnotherAircraftIsNeverSlower) {
  for (const Scene& s : scenes())
    for (const std::string method : {"csa", "alternating"}) {
      tour::TourParams p;
      p.method = method;
      p.turn_radius_m = 40.0;
      p.headings = 8;
      p.cluster_of = s.labels;
      double before = 0.0;
      for (int k = 1; k <= 5; ++k) {
        const auto tours = fleet::plan_fleet_tours(s.points, p, k, fleet::FleetMode::kPartition);
        ASSERT_EQ(tours.size(), std::size_t(k)) << s.name;
        std::vector<int> seen(s.points.size(), 0);
        for (const auto& t : tours)
          for (std::size_t i : t.tour.order) ++seen.at(i);
        EXPECT_TRUE(std::all_of(seen.begin(), seen.end(), [](int c) { return c == 1; })) << s.name << " K=" << k;
        const double longest = longest_m(tours);
        if (k > 1) {
          EXPECT_LE(longest, before + 1e-9) << s.name << " " << method << ": K=" << k << " slower than K-1";
        }
        before = longest;
      }
    }
}
