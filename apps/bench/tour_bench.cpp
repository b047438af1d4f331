// The fixed-wing tour benchmark (issue 11, "Speed"), for `vantage bench --tour`: (a) the ETSP
// order on the TSPLIB instances of the shared data against their proven optima; (b) the tour
// methods on seeded random waypoints, one core. Medians over --repeats runs.
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "bench.hpp"
#include "bench_support.hpp"
#include "vantage/core/error.hpp"
#include "vantage/core/parallel.hpp"
#include "vantage/core/rng.hpp"
#include "vantage/io/tsplib.hpp"
#include "vantage/plan/tour/csa.hpp"
#include "vantage/plan/tour/etsp.hpp"
#include "vantage/plan/tour/headings.hpp"
#include "vantage/plan/tour/spiral.hpp"

#ifndef VANTAGE_SHARED_DATA
#define VANTAGE_SHARED_DATA "../shared/data"
#endif

namespace vantage::bench {

namespace {

namespace fs = std::filesystem;
using namespace plan::tour;

// The targets for the ETSP order: within 3 % of the optimum, under 1 s per instance.
constexpr double kGapTargetPercent = 3.0;
constexpr double kEtspTargetSeconds = 1.0;

void etsp_table(const TourBenchOptions& o) {
  const std::string dir = o.tsplib_dir.empty() ? std::string(VANTAGE_SHARED_DATA) + "/tsplib" : o.tsplib_dir;
  if (!fs::exists(dir + "/optima.txt")) {
    std::printf("tour bench: no TSPLIB optima at %s/optima.txt: ETSP table skipped\n", dir.c_str());
    return;
  }
  const auto optima = io::read_tsplib_optima(dir + "/optima.txt");
  std::vector<io::TsplibInstance> instances;
  for (const auto& [name, optimum] : optima) {
    const std::string path = dir + "/" + name + ".tsp";
    if (!fs::exists(path)) continue;
    io::TsplibInstance inst = io::read_tsplib(path);
    if (inst.points.size() <= o.max_cities) instances.push_back(std::move(inst));
  }
  std::sort(instances.begin(), instances.end(), [](const auto& a, const auto& b) { return a.points.size() < b.points.size(); });
  if (!o.json)
    std::printf(
        "ETSP order on TSPLIB (%s, <= %zu cities, median of %d, 1 thread; targets: gap <= %.0f %%, < %.0f s)\n"
        "  %-10s %5s %9s %9s %7s %8s  %s\n",
        dir.c_str(), o.max_cities, o.repeats, kGapTargetPercent, kEtspTargetSeconds, "instance", "n", "length", "optimum",
        "gap %", "seconds", "target");
  for (const io::TsplibInstance& inst : instances) {
    EtspTour t;
    const double s = median_seconds(o.repeats, [&] { t = etsp_tour(inst.points); });
    const long len = io::tsplib_length(inst.points, t.order), opt = optima.at(inst.name);
    const double gap = 100.0 * static_cast<double>(len - opt) / static_cast<double>(opt);
    const bool met = gap <= kGapTargetPercent && s < kEtspTargetSeconds;
    if (o.json) {
      print_json_line({{"bench", "tour-etsp"},
                       {"instance", inst.name},
                       {"n", inst.points.size()},
                       {"length", len},
                       {"optimum", opt},
                       {"gap_percent", gap},
                       {"seconds", s},
                       {"target_met", met}});
    } else {
      std::printf("  %-10s %5zu %9ld %9ld %7.2f %8.3f  %s\n", inst.name.c_str(), inst.points.size(), len, opt, gap, s,
                  met ? "met" : "MISSED");
    }
  }
}

// What every tour method is given: the waypoints, their ETSP order (computed once), the vehicle.
struct TourProblem {
  std::vector<Vec2> points;
  std::vector<std::size_t> etsp_order;
  double turn_radius_m = 50.0;
  bool closed = true;
};

// One row of the method table: a name and the length (metres) of the tour it plans.
struct TourMethod {
  std::string name;
  std::function<double(const TourProblem&)> length_m;
};

std::vector<TourMethod> tour_methods(const TourBenchOptions& o) {
  const int h = o.headings, b = o.boundary_samples;
  const double delta = o.delta_m;
  char dp_name[32], nb_name[48];
  std::snprintf(dp_name, sizeof dp_name, "dp %d", h);
  std::snprintf(nb_name, sizeof nb_name, "dp %d delta %g m", h, delta);
  // One line per method; the Dubins methods fly the ETSP order.
  return {
      {"etsp order", [](const TourProblem& p) { return etsp_tour(p.points).length_m; }},
      {"alternating",
       [](const TourProblem& p) { return alternating_headings(p.points, p.etsp_order, p.turn_radius_m, p.closed).length_m; }},
      {dp_name, [h](const TourProblem& p) { return dp_headings(p.points, p.etsp_order, p.turn_radius_m, h, p.closed).length_m; }},
      {nb_name,
       [h, delta, b](const TourProblem& p) {
         return dp_neighbourhoods(p.points, p.etsp_order, p.turn_radius_m, h, delta, b, p.closed).length_m;
       }},
      // These two make their own order (the csa row includes its clustering and its DP).
      {"spiral", [](const TourProblem& p) { return spiral_tour(p.points, p.turn_radius_m, p.closed).length_m; }},
      {"csa " + std::to_string(h),
       [h](const TourProblem& p) {
         CsaOptions c;
         c.headings = h;
         return csa_tour(p.points, p.turn_radius_m, p.closed, c).length_m;
       }},
  };
}

void method_table(const TourBenchOptions& o) {
  TourProblem p;
  Rng rng(o.seed);
  for (int k = 0; k < o.waypoints; ++k) p.points.emplace_back(rng.uniform(0, o.side_m), rng.uniform(0, o.side_m));
  p.turn_radius_m = o.turn_radius_m;
  p.etsp_order = etsp_tour(p.points).order;
  if (!o.json)
    std::printf(
        "Tour methods on %d random waypoints (seed %llu) in a %.0f m square, rho %.0f m, closed, median of %d, "
        "1 thread\n  (Dubins methods fly the ETSP order, its time not included; target: dp %d < 2 s)\n"
        "  %-22s %9s %12s\n",
        o.waypoints, static_cast<unsigned long long>(o.seed), o.side_m, o.turn_radius_m, o.repeats, o.headings, "method",
        "seconds", "length m");
  for (const TourMethod& m : tour_methods(o)) {
    double len = 0.0;
    const double s = median_seconds(o.repeats, [&] { len = m.length_m(p); });
    if (o.json)
      print_json_line(
          {{"bench", "tour-methods"}, {"method", m.name}, {"waypoints", o.waypoints}, {"seconds", s}, {"length_m", len}});
    else std::printf("  %-22s %9.4f %12.1f\n", m.name.c_str(), s, len);
  }
}

}  // namespace

void run_tour_bench(const TourBenchOptions& o) {
  if (o.repeats < 1) throw_usage_error("--repeats must be at least 1");
  if (o.waypoints < 2) throw_usage_error("--tour-waypoints must be at least 2");
  ThreadLimit one(1);  // the targets are for one core
  etsp_table(o);
  method_table(o);
}

}  // namespace vantage::bench
