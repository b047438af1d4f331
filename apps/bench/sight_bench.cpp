// The line-of-sight and return-to-home benchmark (issue 34): both checks at a 1 m step along the
// sample city plan, timed against the audit of the same plan in the same run, for
// `vantage bench --sight`. Target: LOS + RTH ≤ 10 % of the audit.
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "bench.hpp"
#include "bench_support.hpp"
#include "vantage/core/error.hpp"
#include "vantage/core/parallel.hpp"
#include "vantage/coverage/audit.hpp"
#include "vantage/coverage/line_of_sight.hpp"
#include "vantage/coverage/return_to_home.hpp"
#include "vantage/coverage/sampling.hpp"
#include "vantage/site/plan_source.hpp"
#include "vantage/site/site.hpp"

namespace vantage::bench {

namespace {

struct SightMedians {
  double audit_s, los_s, rth_s, ratio, cpu_ratio, rth_unbounded_s;
};

void print_sight(const SightBenchOptions& o, std::size_t waypoints, const coverage::Target& target, const coverage::Audit& audit,
                 const coverage::LineOfSight& los, const coverage::ReturnToHome& rth, const SightMedians& m) {
  std::printf("sight: %s + %s, %zu waypoints, %.0f m of legs at a %.2g m step, %d threads, %d repeats (medians)\n",
              o.mesh.c_str(), o.plan.c_str(), waypoints, los.length_m, o.step_m, max_threads(), o.repeats);
  std::printf("  audit (%zu samples, %zu cameras): %.3f s\n", target.size(), audit.cameras.size(), m.audit_s);
  std::printf(
      "  line of sight + Fresnel: %.4f s (%zu rays, %zu distance queries; in sight %.1f %%, certified %.1f %%, "
      "Fresnel clear %.1f %%)\n",
      m.los_s, los.rays, los.distance_queries, los.length_m > 0 ? 100.0 * (1 - los.lost_length_m / los.length_m) : 100.0,
      100.0 * los.certified_share, 100.0 * los.fresnel_share);
  std::printf(
      "  return to home at %.0f m: %.4f s, of which %.4f s the raster (%zu samples, raster cell %.2f m; unsafe %.1f %%, minimum "
      "safe %.1f m)\n",
      o.rth_altitude_m, m.rth_s, rth.raster_seconds, rth.samples, rth.cell_m, 100.0 * rth.unsafe_share,
      rth.min_safe_rth_altitude_m);
  std::printf("  LOS + RTH = %.1f %% of the audit's wall time (target <= 10 %%), %.1f %% of its CPU time\n", 100.0 * m.ratio,
              100.0 * m.cpu_ratio);
}

// The same return without the height bound (every cell raised by the clearance disc): its time,
// and whether the answer is the same.
void print_unbounded(double bounded_s, double unbounded_s, double cpu_ratio, const coverage::ReturnToHome& a,
                     const coverage::ReturnToHome& b) {
  const bool same = a.unsafe_samples == b.unsafe_samples && a.unsafe_share == b.unsafe_share &&
                    a.min_safe_rth_altitude_m == b.min_safe_rth_altitude_m && a.worst.at == b.worst.at &&
                    a.worst.required_z == b.worst.required_z;
  std::printf(
      "  return to home without the height bound: %.4f s (with it %.2fx faster in wall time, %.2fx in CPU time); same result: "
      "%s\n",
      unbounded_s, bounded_s > 0 ? unbounded_s / bounded_s : 0.0, cpu_ratio, same ? "yes" : "NO");
}

SightBenchOptions checked(const SightBenchOptions& in) {
  SightBenchOptions o = in;
  if (o.mesh.empty()) o.mesh = SightBenchOptions{}.mesh;  // --sight without a value
  if (o.repeats < 1) throw_usage_error("--repeats must be at least 1");
  if (!(o.step_m > 0)) throw_usage_error("--sight-step must be a positive number of metres");
  return o;
}

}  // namespace

void run_sight_bench(const SightBenchOptions& in) {
  const SightBenchOptions o = checked(in);
  site::SiteInputs si;
  si.meshes = {o.mesh};
  const site::Site site = site::load_site(si);
  site::PlanInputs pi;
  pi.waypoints = o.plan;
  const site::LoadedPlan plan = site::load_plan(pi, site);
  const std::vector<Vec3> route = plan.positions();
  const coverage::Target target = coverage::build_site_target(site);
  // The pilot stands on the ground 20 m inside the south-west corner (the take-off point, also
  // home); the first waypoint of the sample plan is over a roof terrace walled in on all sides.
  const Aabb3& b = site.scene.bounds();
  const coverage::Observer pilot = coverage::observer_at(site.scene, b.min.x() + 20, b.min.y() + 20, 1.8, "pilot", "--pilot");
  const Vec3 home(pilot.position.x(), pilot.position.y(), pilot.position.z() - 1.8);
  coverage::LineOfSightSettings ls;
  ls.step_m = o.step_m;
  coverage::RthSettings rs;
  rs.altitude_m = o.rth_altitude_m;
  rs.step_m = o.step_m;
  coverage::RthSettings unbounded = rs;
  unbounded.height_bound = false;
  coverage::AuditSettings as;
  std::vector<double> audit_s, los_s, rth_s, ratios, cpu_ratios, rth_unbounded_s, bound_cpu_gain;
  coverage::LineOfSight los;
  coverage::ReturnToHome rth, rth_unbounded;
  coverage::Audit audit;
  // Wall time on a loaded 2-core machine jumps by a scheduler slice whenever a worker thread is
  // preempted; CPU time (all threads) does not, so both ratios are given.
  auto timed = [](auto&& f, double& cpu) {
    const double c0 = cpu_seconds();
    const double w = seconds_of(f);
    cpu = cpu_seconds() - c0;
    return w;
  };
  for (int r = 0; r < o.repeats; ++r) {
    double ca0 = 0, cl = 0, ch = 0, ca1 = 0;
    const double a0 = timed([&] { audit = coverage::audit_plan(site.scene, target, route, as); }, ca0);
    const double l = timed([&] { los = coverage::line_of_sight(site.scene, route, false, {pilot}, {pilot}, ls); }, cl);
    const double h = timed([&] { rth = coverage::return_to_home(site.scene, route, false, home, rs, &target); }, ch);
    const double a1 = timed([&] { audit = coverage::audit_plan(site.scene, target, route, as); }, ca1);
    double cu = 0;
    rth_unbounded_s.push_back(
        timed([&] { rth_unbounded = coverage::return_to_home(site.scene, route, false, home, unbounded, &target); }, cu));
    bound_cpu_gain.push_back(ch > 0 ? cu / ch : 0.0);
    audit_s.push_back(0.5 * (a0 + a1));
    los_s.push_back(l);
    rth_s.push_back(h);
    // Neighbouring timings: a ratio that holds on a machine whose load changes.
    ratios.push_back((l + h) / (0.5 * (a0 + a1)));
    cpu_ratios.push_back((cl + ch) / (0.5 * (ca0 + ca1)));
    if (std::getenv("VANTAGE_BENCH_VERBOSE"))
      std::printf("  repeat %d: audit %.4f / %.4f s, LOS %.4f s, RTH %.4f s (CPU %.4f, %.4f, %.4f, %.4f s)\n", r, a0, a1, l, h,
                  ca0, ca1, cl, ch);
  }
  const SightMedians m{median(audit_s), median(los_s),      median(rth_s),
                       median(ratios),  median(cpu_ratios), median(rth_unbounded_s)};
  print_sight(o, route.size(), target, audit, los, rth, m);
  print_unbounded(m.rth_s, m.rth_unbounded_s, median(bound_cpu_gain), rth, rth_unbounded);
}

}  // namespace vantage::bench
