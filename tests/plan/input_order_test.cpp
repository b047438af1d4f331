// The tour and trajectory methods depend on the set of waypoints, not on the order they are
// given in: each runs on its input in a canonical order and maps the result back, so a shuffled
// input flies the same points in the same sequence (a closed tour up to where it starts).
#include <gtest/gtest.h>

#include <algorithm>
#include <string>
#include <vector>

#include "../support/scenes.hpp"
#include "tour_points.hpp"
#include "vantage/core/rng.hpp"
#include "vantage/io/obj_writer.hpp"
#include "vantage/plan/tour/plan_tour.hpp"
#include "vantage/plan/trajectory/plan_trajectory.hpp"
#include "vantage/site/site.hpp"

namespace vantage {
namespace {

namespace tour = plan::tour;
namespace tj = plan::trajectory;

// Fisher–Yates with the project's Rng on [from, n) (std::shuffle's draws are implementation-defined).
template <class T>
std::vector<std::size_t> shuffle(std::vector<T>& v, Rng& rng, std::size_t from = 0) {
  std::vector<std::size_t> perm(v.size());
  for (std::size_t k = 0; k < perm.size(); ++k) perm[k] = k;
  for (std::size_t k = v.size() - 1; k > from; --k) {
    const std::size_t j = from + rng.below(k - from + 1);
    std::swap(v[k], v[j]), std::swap(perm[k], perm[j]);
  }
  return perm;  // v[k] is the old v[perm[k]]
}

template <class P>
std::vector<P> visited(const std::vector<P>& pts, const std::vector<std::size_t>& order) {
  std::vector<P> out;
  for (const std::size_t k : order) out.push_back(pts[k]);
  return out;
}

// A closed loop's points from its lexicographically smallest point on.
std::vector<Vec2> from_smallest(std::vector<Vec2> v) {
  const auto it = std::min_element(v.begin(), v.end(), [](const Vec2& a, const Vec2& b) {
    return a.x() != b.x() ? a.x() < b.x() : a.y() < b.y();
  });
  std::rotate(v.begin(), it, v.end());
  return v;
}

// Three scenes: uniform, four tight clusters, and a 5 × 5 lattice (ties in x and y).
std::vector<std::vector<Vec2>> tour_scenes() {
  std::vector<std::vector<Vec2>> s{vantage::test::random_xy(24, 5)};
  Rng rng(9);
  std::vector<Vec2> blobs;
  for (int k = 0; k < 24; ++k) blobs.emplace_back(250.0 * (k % 4) + rng.uniform(0, 60), 300.0 * (k % 2) + rng.uniform(0, 60));
  s.push_back(blobs);
  std::vector<Vec2> grid;
  for (int j = 0; j < 5; ++j)
    for (int i = 0; i < 5; ++i) grid.emplace_back(80.0 * i, 80.0 * j);
  s.push_back(grid);
  return s;
}

TEST(InputOrder, EveryTourMethodGivesTheSameTourForAShuffledInput) {
  for (const std::string& method : tour::tour_method_names())
    for (bool closed : {true, false}) {
      tour::TourParams p;
      p.method = method;
      p.closed = closed;
      p.turn_radius_m = 30.0;
      p.ga_generations = 30;
      p.gwo_iterations = 30;
      int scene = 0;
      for (std::vector<Vec2> pts : tour_scenes()) {
        const tour::PlannedTour ref = tour::plan_tour(pts, p);
        const std::vector<Vec2> ref_seq = visited(pts, ref.tour.order);
        Rng rng(100 + scene++);
        for (int s = 0; s < 2; ++s) {
          shuffle(pts, rng);
          const tour::PlannedTour t = tour::plan_tour(pts, p);
          const std::string what = method + (closed ? " closed" : " open") + ", scene " + std::to_string(scene) + ", shuffle " +
                                   std::to_string(s);
          EXPECT_NEAR(t.tour.length_m(), ref.tour.length_m(), 1e-9 * ref.tour.length_m()) << what;
          const std::vector<Vec2> seq = visited(pts, t.tour.order);
          if (closed) {
            EXPECT_EQ(t.tour.order.front(), 0u) << what << ": a closed tour starts at the first waypoint";
            EXPECT_EQ(from_smallest(seq), from_smallest(ref_seq)) << what;
          } else {
            EXPECT_EQ(seq, ref_seq) << what;
          }
        }
      }
    }
}

TEST(InputOrder, ClusterLabelsFollowTheirWaypoints) {
  std::vector<Vec2> pts = tour_scenes()[1];
  tour::TourParams p;
  p.turn_radius_m = 30.0;
  for (std::size_t k = 0; k < pts.size(); ++k) p.cluster_of.push_back(int(k % 4));
  const tour::PlannedTour ref = tour::plan_tour(pts, p);
  Rng rng(4);
  const std::vector<std::size_t> perm = shuffle(pts, rng);
  tour::TourParams q = p;
  for (std::size_t k = 0; k < pts.size(); ++k) q.cluster_of[k] = p.cluster_of[perm[k]];
  EXPECT_NEAR(tour::plan_tour(pts, q).tour.length_m(), ref.tour.length_m(), 1e-9 * ref.tour.length_m());
}

TEST(InputOrder, EveryTrajectoryMethodKeepsItsStartAndIgnoresTheOrderOfTheRest) {
  const std::string dir = vantage::testing::temp_dir("input_order_scene");
  io::write_obj(dir + "/plane.obj", vantage::testing::plane_mesh(0, 0, 200));
  site::SiteInputs in;
  in.meshes = {dir + "/plane.obj"};
  const site::Site site = site::load_site(in);
  Rng rng(21);
  std::vector<Vec3> wps;
  for (int k = 0; k < 10; ++k) wps.emplace_back(rng.uniform(20, 180), rng.uniform(20, 180), rng.uniform(30, 50));
  for (const std::string method : {"som", "3daa", "ea", "tos"}) {
    tj::TrajectoryParams p;
    p.method = method;
    p.ea_generations = 10;
    p.ea_population = 12;
    std::vector<Vec3> pts = wps;
    const tj::Trajectory ref = tj::plan_trajectory(site, pts, p);
    const std::vector<Vec3> ref_seq = visited(ref.waypoints, ref.order);
    for (int s = 0; s < 2; ++s) {
      shuffle(pts, rng, 1);  // p₁ stays the start
      const tj::Trajectory t = tj::plan_trajectory(site, pts, p);
      EXPECT_DOUBLE_EQ(t.profile.time_s, ref.profile.time_s) << method << ", shuffle " << s;
      EXPECT_EQ(visited(t.waypoints, t.order), ref_seq) << method << ", shuffle " << s;
      EXPECT_EQ(t.waypoints.front(), wps.front()) << method;
    }
  }
}

}  // namespace
}  // namespace vantage
