// `vantage bench --planners` (issue 26): the library's two fleet partitioners measured on the
// same inputs in one run: tour::plan_cluster_fleet (clusters assigned min-max by Dubins tour
// length) against fleet::partition_waypoints (k-means then single-waypoint moves by multirotor
// loop time), each scored by both families' makespans: the longest csa Dubins tour of a share,
// and the slowest SOM trajectory of a share over a mesh. Ratios (a/b) per input, medians; one
// thread. (Its ETSP table went with plan::short_tour_order: the flight order is now
// tour::etsp_tour's open path, the better of the two by 3-13 % on 34 of 34 inputs.)
#include <algorithm>
#include <cstdio>
#include <string>
#include <vector>

#include "bench.hpp"
#include "bench_support.hpp"
#include "vantage/core/parallel.hpp"
#include "vantage/core/rng.hpp"
#include "vantage/plan/fleet/fleet.hpp"
#include "vantage/plan/tour/cluster_fleet.hpp"
#include "vantage/plan/trajectory/plan_trajectory.hpp"
#include "vantage/site/site.hpp"

namespace vantage::bench {

namespace {

namespace tour = plan::tour;
namespace fleet = plan::fleet;
namespace tj = plan::trajectory;

struct Scene {
  std::string name;
  std::vector<Vec2> xy;
};

// Uniform in a square, or `blobs` clusters in it (each uniform in a square of side / 10).
Scene random_scene(int n, int blobs, double side_m, std::uint64_t seed) {
  Scene s;
  s.name = (blobs > 0 ? "blobs" + std::to_string(blobs) + "-" : "uniform-") + std::to_string(n) + "-s" + std::to_string(seed);
  Rng rng(seed);
  std::vector<Vec2> centres;
  for (int b = 0; b < blobs; ++b) centres.emplace_back(rng.uniform(0, side_m), rng.uniform(0, side_m));
  for (int k = 0; k < n; ++k) {
    if (blobs == 0) {
      s.xy.emplace_back(rng.uniform(0, side_m), rng.uniform(0, side_m));
    } else {
      const Vec2& c = centres[std::size_t(k % blobs)];
      s.xy.emplace_back(c.x() + rng.uniform(-side_m / 20.0, side_m / 20.0), c.y() + rng.uniform(-side_m / 20.0, side_m / 20.0));
    }
  }
  return s;
}

struct Ratios {
  std::vector<double> length, seconds;
};

void print_median(const PlannersBenchOptions& o, const char* regime, const Ratios& r, const char* a, const char* b) {
  if (r.length.empty()) return;
  if (o.json) {
    print_json_line({{"bench", "planners-median"},
                     {"regime", regime},
                     {"inputs", r.length.size()},
                     {"length_ratio", median(r.length)},
                     {"seconds_ratio", median(r.seconds)}});
    return;
  }
  std::printf("  median over %-24s %3zu inputs: length %s/%s %.4f (min %.4f, max %.4f), time %s/%s %.3f\n", regime,
              r.length.size(), a, b, median(r.length), *std::min_element(r.length.begin(), r.length.end()),
              *std::max_element(r.length.begin(), r.length.end()), a, b, median(r.seconds));
}

// The shares of each partitioner, as input indices.
using Shares = std::vector<std::vector<std::size_t>>;

Shares cluster_shares(const std::vector<Vec2>& xy, int k, const tour::TourParams& p) {
  Shares out;
  for (const auto& a : tour::plan_cluster_fleet(xy, k, p).aircraft) {
    std::vector<std::size_t> s = a.planned.tour.order;
    std::sort(s.begin(), s.end());
    out.push_back(s);
  }
  return out;
}

double longest_tour_m(const std::vector<Vec2>& xy, const Shares& shares, const tour::TourParams& p) {
  double m = 0.0;
  for (const auto& s : shares) {
    std::vector<Vec2> sub;
    for (std::size_t i : s) sub.push_back(xy[i]);
    m = std::max(m, sub.size() == 1 ? 0.0 : tour::plan_tour(sub, p).tour.length_m());
  }
  return m;
}

double slowest_trajectory_s(const site::Site& site, const std::vector<Vec3>& pts, const Shares& shares) {
  tj::TrajectoryParams p;
  p.method = "som";
  double m = 0.0;
  for (const auto& s : shares) {
    if (s.size() < 2) return -1.0;  // a multirotor loop needs two waypoints
    std::vector<Vec3> sub;
    for (std::size_t i : s) sub.push_back(pts[i]);
    m = std::max(m, tj::plan_trajectory(site, sub, p).profile.time_s);
  }
  return m;
}

// Fleet partitioners, each share flown by both families.
void fleet_rows(const PlannersBenchOptions& o) {
  site::SiteInputs in;
  in.meshes = {o.mesh};
  const site::Site site = site::load_site(in);
  const Aabb3 box = site.scene.bounds();
  const double side = std::min(box.max.x() - box.min.x(), box.max.y() - box.min.y());
  tour::TourParams tp;
  tp.method = "csa";
  tp.turn_radius_m = o.turn_radius_m;
  if (!o.json)
    std::printf(
        "Fleet partitioners: a = plan_cluster_fleet (clusters, min-max Dubins length), b = partition_waypoints "
        "(k-means + moves, multirotor loop time); %s, rho %.0f m; makespans: the longest csa tour, the slowest SOM "
        "trajectory of a share\n  %-18s %2s %10s %10s %7s %9s %9s %7s %8s %8s\n",
        o.mesh.c_str(), o.turn_radius_m, "input", "K", "a tour m", "b tour m", "a/b", "a traj s", "b traj s", "a/b", "a s",
        "b s");
  Ratios tours, trajectories;
  for (std::uint64_t seed = 1; seed <= std::uint64_t(o.seeds); ++seed)
    for (int blobs : {0, 4}) {
      Scene s = random_scene(o.fleet_waypoints, blobs, side, seed);
      std::vector<Vec3> pts;
      for (Vec2& p : s.xy) {
        p += box.min.head<2>();
        const auto top = site.scene.top_surface(p.x(), p.y());
        pts.emplace_back(p.x(), p.y(), (top ? top->position.z() : box.max.z()) + 40.0);
      }
      for (int k : {2, 3, 4}) {
        Shares a, b;
        const double sa = median_seconds(o.repeats, [&] { a = cluster_shares(s.xy, k, tp); });
        const double sb = median_seconds(o.repeats, [&] { b = fleet::partition_waypoints(pts, k, tj::VehicleLimits{}, 1, 2); });
        const double ta = longest_tour_m(s.xy, a, tp), tb = longest_tour_m(s.xy, b, tp);
        const double ja = slowest_trajectory_s(site, pts, a), jb = slowest_trajectory_s(site, pts, b);
        if (!o.json)
          std::printf("  %-18s %2d %10.1f %10.1f %7.4f %9.1f %9.1f %7.4f %8.4f %8.4f\n", s.name.c_str(), k, ta, tb, ta / tb, ja,
                      jb, ja > 0 ? ja / jb : 0.0, sa, sb);
        else
          print_json_line({{"bench", "planners-fleet"},
                           {"input", s.name},
                           {"uavs", k},
                           {"a_tour_m", ta},
                           {"b_tour_m", tb},
                           {"a_trajectory_s", ja},
                           {"b_trajectory_s", jb},
                           {"a_seconds", sa},
                           {"b_seconds", sb}});
        tours.length.push_back(ta / tb), tours.seconds.push_back(sa / std::max(sb, 1e-9));
        if (ja > 0) trajectories.length.push_back(ja / jb), trajectories.seconds.push_back(sa / std::max(sb, 1e-9));
      }
    }
  print_median(o, "fleet, tour makespan", tours, "a", "b");
  print_median(o, "fleet, trajectory makespan", trajectories, "a", "b");
}

}  // namespace

void run_planners_bench(const PlannersBenchOptions& o) {
  const ThreadLimit one(1);
  fleet_rows(o);
}

}  // namespace vantage::bench
