// vantage bench --trajectory: Algorithm 2 on random waypoints over a mesh, one thread: the whole
// plan_trajectory call, then its parts timed alone on the same input — SOM, LIO (E(Γ)
// evaluations of the touched curves and of the whole chain), one E(Γ), the clearance check.
#include <algorithm>
#include <cstdio>

#include "bench.hpp"
#include "bench_support.hpp"
#include "vantage/core/parallel.hpp"
#include "vantage/core/rng.hpp"
#include "vantage/plan/trajectory/lio.hpp"
#include "vantage/plan/trajectory/plan_trajectory.hpp"
#include "vantage/plan/trajectory/som.hpp"
#include "vantage/site/site.hpp"

namespace vantage::bench {

namespace tj = plan::trajectory;

namespace {

// Issue 35's study: Algorithm 2 (SOM + LIO) against the EA on 30 random scenes of 6–16
// waypoints over the same mesh, 10–40 m above it; how often each is the faster flight.
void som_against_ea(const site::Site& site, std::uint64_t seed) {
  constexpr int kScenes = 30;
  const Aabb3 box = site.scene.bounds();
  Rng rng(seed + 1000);
  int som_wins = 0, ea_wins = 0;
  std::vector<double> ratio;
  double som_s = 0.0, ea_s = 0.0;
  for (int k = 0; k < kScenes; ++k) {
    const std::size_t n = 6 + rng.below(11);
    std::vector<Vec3> wps;
    while (wps.size() < n) {
      const double x = rng.uniform(box.min.x(), box.max.x()), y = rng.uniform(box.min.y(), box.max.y());
      if (const auto top = site.scene.top_surface(x, y)) wps.emplace_back(x, y, top->position.z() + rng.uniform(10.0, 40.0));
    }
    tj::TrajectoryParams p;
    p.method = "som";
    const tj::Trajectory som = tj::plan_trajectory(site, wps, p);
    p.method = "ea";
    const tj::Trajectory ea = tj::plan_trajectory(site, wps, p);
    som_s += som.seconds, ea_s += ea.seconds;
    if (som.profile.time_s < ea.profile.time_s - 1e-9) ++som_wins;
    if (ea.profile.time_s < som.profile.time_s - 1e-9) ++ea_wins;
    ratio.push_back(som.profile.time_s / ea.profile.time_s);
  }
  std::sort(ratio.begin(), ratio.end());
  std::printf(
      "  som against ea on %d random scenes (6-16 waypoints): som faster on %d, ea faster on %d; som/ea flight time "
      "median %.3f (min %.3f, max %.3f); compute %.2f s vs %.2f s in all\n",
      kScenes, som_wins, ea_wins, ratio[ratio.size() / 2], ratio.front(), ratio.back(), som_s, ea_s);
}

// o.waypoints random points over the site, each o.min_height_m … o.max_height_m above the surface.
std::vector<Vec3> random_waypoints(const site::Site& site, const TrajectoryBenchOptions& o) {
  const Aabb3 box = site.scene.bounds();
  Rng rng(o.seed);
  std::vector<Vec3> wps;
  while (wps.size() < std::size_t(o.waypoints)) {
    const double x = rng.uniform(box.min.x(), box.max.x()), y = rng.uniform(box.min.y(), box.max.y());
    const auto top = site.scene.top_surface(x, y);
    if (top) wps.emplace_back(x, y, top->position.z() + rng.uniform(o.min_height_m, o.max_height_m));
  }
  return wps;
}

}  // namespace

void run_trajectory_bench(const TrajectoryBenchOptions& o) {
  const ThreadLimit one(1);
  site::SiteInputs in;
  in.meshes = {o.mesh.empty() ? "meshes/city_small.obj" : o.mesh};
  const site::Site site = site::load_site(in);
  const std::vector<Vec3> wps = random_waypoints(site, o);
  tj::TrajectoryParams p;
  p.method = "som";
  tj::Trajectory t;
  const double total = median_seconds(o.repeats, [&] { t = tj::plan_trajectory(site, wps, p); });
  // auto: every method in turn, as `plan trajectory` runs them (the audit of each aside).
  std::vector<std::pair<std::string, double>> method_s, method_time;
  const double auto_s = median_seconds(o.repeats, [&] {
    method_s.clear(), method_time.clear();
    for (const auto& m : tj::auto_method_order()) {
      tj::TrajectoryParams q = p;
      q.method = m;
      const tj::Trajectory a = tj::plan_trajectory(site, wps, q);
      method_s.emplace_back(m, a.seconds);
      method_time.emplace_back(m, a.profile.time_s);
    }
  });
  // The parts alone, as plan_trajectory runs them (the SOM in time-scaled space).
  std::vector<Vec3> scaled;
  const double zscale = p.limits.v_hor / p.limits.v_ver;
  for (const Vec3& w : wps) scaled.emplace_back(w.x(), w.y(), w.z() * zscale);
  tj::SomTour som;
  tj::SomParams sp;
  const double som_s = median_seconds(o.repeats, [&] { som = tj::som_tour(scaled, sp); });
  for (Vec3& v : som.visit) v.z() /= zscale;
  const tj::BezierChain start = tj::initial_chain(som.visit, true);
  const double lio_s = median_seconds(o.repeats, [&] { (void)tj::optimise_chain(start, p.limits, false, p.lio); });
  const double eval_s = median_seconds(std::max(o.repeats, 5), [&] { (void)tj::travel_time(t.chain, p.limits, false, 0.5); });
  std::printf(
      "Trajectory (Algorithm 2: SOM + LIO) through %d random waypoints over %s, %.0f-%.0f m above the surface, "
      "1 thread, median of %d\n",
      o.waypoints, in.meshes[0].c_str(), o.min_height_m, o.max_height_m, o.repeats);
  std::printf("  auto (every method)       %8.3f s   (target <= 10 s):", auto_s);
  for (std::size_t k = 0; k < method_s.size(); ++k)
    std::printf(" %s %.2f s -> %.1f s%s", method_s[k].first.c_str(), method_s[k].second, method_time[k].second,
                k + 1 < method_s.size() ? "," : "\n");
  std::printf("  plan_trajectory, som      %8.3f s   (target < 10 s)\n", total);
  std::printf("    SOM order               %8.3f s   %5.1f %%\n", som_s, 100.0 * som_s / total);
  std::printf("    LIO (E(Gamma) windows)  %8.3f s   %5.1f %%\n", lio_s, 100.0 * lio_s / total);
  std::printf("    clearance + repair      %8.3f s   %5.1f %%   (%zu via points)\n", t.clearance_seconds,
              100.0 * t.clearance_seconds / total, t.vias);
  std::printf("  one E(Gamma), whole chain %8.2f ms  (%zu curves, %.0f m, ds 0.5 m)\n", 1000.0 * eval_s, t.chain.curves(),
              t.profile.length_m);
  std::size_t own = 0;
  for (const auto& c : t.clearance) own += c.violated && c.waypoint_too_close ? 1 : 0;
  std::printf(
      "  trajectory: %.1f s, %.0f m, least clearance %.2f m, %zu curve(s) closer than %.0f m (%zu of them at a "
      "waypoint that is itself that close)\n",
      t.profile.time_s, t.profile.length_m, t.min_clearance_m(), t.violations(), p.clearance_m, own);
  som_against_ea(site, o.seed);
}

}  // namespace vantage::bench
