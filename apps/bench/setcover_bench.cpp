// Greedy set cover benchmark: 10k candidates × 1M samples with synthetic but realistic visible
// sets — discs of a raster (the footprints of candidates at four heights, fewer of the higher
// ones, as the candidate lattice makes them) with shadow sectors cut out behind random
// occluders. Reports build and cover time, the compact sets' memory and the process's peak RSS.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include "bench.hpp"
#include "bench_support.hpp"
#include "vantage/core/rng.hpp"
#include "vantage/plan/set_cover.hpp"

namespace vantage::bench {

namespace {

struct Shadow {
  double angle0, width, from_r2;  // sector [angle0, angle0 + width) beyond radius² from_r2
};

// Footprint radii (cells) of four candidate heights; drawn with probability ∝ 1/R², which is
// how a lattice of spacing ∝ R populates each height.
constexpr double kRadiiCells[4] = {25.0, 50.0, 75.0, 100.0};

// One candidate's footprint: a disc of the raster with shadow sectors behind its occluders.
struct Footprint {
  double cx = 0, cy = 0, radius = 0;
  std::vector<Shadow> shadows;
};

void draw_footprint(MtRng& rng, int side, Footprint& fp) {
  double wsum = 0.0;
  for (double r : kRadiiCells) wsum += 1.0 / (r * r);
  double u = rng.uniform01() * wsum;
  fp.radius = kRadiiCells[3];
  for (double r : kRadiiCells) {
    u -= 1.0 / (r * r);
    if (u <= 0.0) {
      fp.radius = r;
      break;
    }
  }
  fp.cx = rng.uniform01() * side;
  fp.cy = rng.uniform01() * side;
  fp.shadows.clear();
  const int occluders = static_cast<int>(rng.uniform01() * 4.0);
  for (int k = 0; k < occluders; ++k) {
    const double d = (0.2 + 0.6 * rng.uniform01()) * fp.radius;
    fp.shadows.push_back({rng.uniform01() * 2.0 * M_PI, 0.15 + 0.35 * rng.uniform01(), d * d});
  }
}

bool shadowed(const std::vector<Shadow>& shadows, double dx, double dy) {
  const double r2 = dx * dx + dy * dy;
  for (const Shadow& s : shadows) {
    if (r2 < s.from_r2) continue;
    double a = std::atan2(dy, dx) - s.angle0;
    a -= 2.0 * M_PI * std::floor(a / (2.0 * M_PI));
    if (a < s.width) return true;
  }
  return false;
}

// The cells of the footprint outside its shadows, as runs of ids row by row.
void visible_runs(const Footprint& fp, int side, std::vector<plan::IdRun>& runs) {
  runs.clear();
  const int y0 = std::max(0, static_cast<int>(std::ceil(fp.cy - fp.radius))),
            y1 = std::min(side - 1, static_cast<int>(fp.cy + fp.radius));
  for (int y = y0; y <= y1; ++y) {
    const double dy = y + 0.5 - fp.cy, half = std::sqrt(std::max(0.0, fp.radius * fp.radius - dy * dy));
    const int x0 = std::max(0, static_cast<int>(std::ceil(fp.cx - half - 0.5))),
              x1 = std::min(side - 1, static_cast<int>(std::floor(fp.cx + half - 0.5)));
    std::uint32_t run_begin = 0;
    bool open = false;
    for (int x = x0; x <= x1; ++x) {
      const bool seen = !shadowed(fp.shadows, x + 0.5 - fp.cx, dy);
      const auto id = static_cast<std::uint32_t>(static_cast<std::size_t>(y) * side + x);
      if (seen && !open) run_begin = id, open = true;
      if (!seen && open) runs.push_back({run_begin, id}), open = false;
    }
    if (open) runs.push_back({run_begin, static_cast<std::uint32_t>(static_cast<std::size_t>(y) * side + x1 + 1)});
  }
}

plan::RunSets synthetic_sets(const SetCoverBenchOptions& o) {
  MtRng rng(o.seed);
  plan::RunSets sets;
  Footprint fp;
  std::vector<plan::IdRun> runs;
  for (std::size_t c = 0; c < o.candidates; ++c) {
    draw_footprint(rng, o.raster_side, fp);
    visible_runs(fp, o.raster_side, runs);
    sets.add_runs(runs);
  }
  return sets;
}

}  // namespace

void run_setcover_bench(const SetCoverBenchOptions& o) {
  const std::size_t samples = static_cast<std::size_t>(o.raster_side) * o.raster_side;
  const auto t0 = Clock::now();
  const plan::RunSets sets = synthetic_sets(o);
  const double build_s = seconds_since(t0);
  const std::vector<float> weights(samples, 1.0f);
  plan::SetCoverParams p;
  p.target_fraction = o.target_fraction;
  plan::SetCoverResult r;
  const double cover_s = seconds_of([&] { r = plan::greedy_set_cover(sets, weights, p); });

  std::printf("setcover: %zu candidates x %zu samples, %llu visible pairs in %zu runs\n", sets.sets(), samples,
              static_cast<unsigned long long>(sets.elements()), sets.runs());
  std::printf("setcover: compact sets %.1f MB (as uint32 ids they would be %.1f MB)\n", sets.bytes() / 1e6,
              (sets.elements() * 4.0 + (sets.sets() + 1) * 8.0) / 1e6);
  std::printf("setcover: build %.2f s, greedy %.2f s: %zu sets chosen, coverage %.4f (%s; reachable %.4f)\n", build_s, cover_s,
              r.chosen.size(), r.coverage(), plan::set_cover_status_name(r.status).c_str(), r.reachable_fraction);
  std::printf("setcover: %llu gain evaluations (%.2f per candidate), %llu element visits (%.2f x all pairs)\n",
              static_cast<unsigned long long>(r.gain_evaluations),
              static_cast<double>(r.gain_evaluations) / static_cast<double>(std::max<std::size_t>(1, sets.sets())),
              static_cast<unsigned long long>(r.elements_scanned),
              static_cast<double>(r.elements_scanned) / static_cast<double>(std::max<std::uint64_t>(1, sets.elements())));
  std::printf("setcover: peak RSS %.1f MB\n", peak_rss_mb());
}

}  // namespace vantage::bench
