#include "vantage/coverage/revisit.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

#include "vantage/core/budget.hpp"
#include "vantage/core/error.hpp"
#include "vantage/core/parallel.hpp"

namespace vantage::coverage {
namespace {

// One camera position at one time of the horizon.
struct Event {
  double t = 0.0;
  std::uint32_t route = 0, position = 0, camera = 0;  // camera: index into the concatenated positions
};

// Samples per parallel block: big enough that the per-event binary search into each camera's
// visible set is amortised, small enough that a block's accumulators stay in L2.
constexpr std::size_t kBlockSamples = 4096;

// The first index into the concatenated positions of each route: a route with the same
// positions as an earlier one (aircraft spaced on one loop) shares its cameras, traced once.
std::vector<std::uint32_t> camera_base(const std::vector<TimedRoute>& routes, std::vector<Vec3>& cameras) {
  std::vector<std::uint32_t> base(routes.size());
  for (std::size_t r = 0; r < routes.size(); ++r) {
    std::size_t same = r;
    for (std::size_t q = 0; q < r && same == r; ++q)
      if (routes[q].positions == routes[r].positions) same = q;
    if (same < r) {
      base[r] = base[same];
      continue;
    }
    base[r] = static_cast<std::uint32_t>(cameras.size());
    cameras.insert(cameras.end(), routes[r].positions.begin(), routes[r].positions.end());
  }
  return base;
}

std::vector<Event> horizon_events(const std::vector<TimedRoute>& routes, const std::vector<std::uint32_t>& base,
                                  double horizon_s) {
  std::vector<Event> events;
  for (std::size_t r = 0; r < routes.size(); ++r) {
    const TimedRoute& route = routes[r];
    std::uint32_t camera = base[r];
    if (route.positions.size() != route.times_s.size() || route.positions.empty())
      throw Error(ErrorCategory::kInternal, "revisit: a route needs one time per position and at least one position");
    if (!(route.period_s > 0.0) || !std::isfinite(route.period_s) || !std::isfinite(route.offset_s))
      throw Error(ErrorCategory::kInternal, "revisit: a route's period must be positive and finite");
    for (std::size_t i = 0; i < route.times_s.size(); ++i, ++camera) {
      const double t0 = route.times_s[i] - route.offset_s;
      if (!std::isfinite(t0) || (i > 0 && route.times_s[i] < route.times_s[i - 1]))
        throw Error(ErrorCategory::kInternal, "revisit: a route's times must be finite and ascending");
      // The first repetition at or after time 0.
      double t = t0 - std::floor(t0 / route.period_s) * route.period_s;
      for (; t < horizon_s; t += route.period_s)
        events.push_back({t, static_cast<std::uint32_t>(r), static_cast<std::uint32_t>(i), camera});
    }
  }
  std::sort(events.begin(), events.end(), [](const Event& a, const Event& b) {
    if (a.t != b.t) return a.t < b.t;
    if (a.route != b.route) return a.route < b.route;
    return a.position < b.position;
  });
  return events;
}

}  // namespace

void RevisitSettings::validate() const {
  if (!(horizon_s > 0.0) || !std::isfinite(horizon_s)) throw_usage_error("`horizon_s` must be a positive number of seconds");
  if (!(continuous_s > 0.0) || !std::isfinite(continuous_s))
    throw Error(ErrorCategory::kInternal, "revisit: the continuous-visit gap must be positive");
}

RevisitResult revisit(const VisibilityKernel& kernel, const std::vector<TimedRoute>& routes, const RevisitSettings& settings) {
  settings.validate();
  const double horizon = settings.horizon_s;
  std::vector<Vec3> cameras;
  const std::vector<std::uint32_t> base = camera_base(routes, cameras);
  const std::vector<Event> events = horizon_events(routes, base, horizon);
  // Each distinct position is traced once: a loop flown again sees the same samples.
  const VisibleSets sets = kernel.visible_sets(cameras);
  const std::size_t n = kernel.target().size();
  RevisitResult out;
  out.horizon_s = horizon;
  out.events = events.size();
  constexpr float kInf = std::numeric_limits<float>::infinity();
  out.revisit_s.assign(n, kInf);
  out.mean_gap_s.assign(n, kInf);
  out.observations.assign(n, 0);
  parallel_for(n, kBlockSamples, [&](std::size_t begin, std::size_t end) {
    const std::size_t m = end - begin;
    std::vector<double> first(m, 0.0), last(m, 0.0), max_gap(m, 0.0), gap_sum(m, 0.0);
    std::vector<std::uint32_t> count(m, 0), gaps(m, 0);
    for (const Event& e : events) {
      if (((&e - events.data()) & 1023) == 0) kernel.options().budget.check("the revisit trace");  // a clock read per 1024 events
      const std::uint32_t* lo = sets.ids.data() + sets.offsets[e.camera];
      const std::uint32_t* hi = sets.ids.data() + sets.offsets[e.camera + 1];
      for (const std::uint32_t* id = std::lower_bound(lo, hi, static_cast<std::uint32_t>(begin)); id != hi && *id < end; ++id) {
        const std::size_t k = *id - begin;
        if (count[k] == 0) {
          first[k] = e.t;
        } else {
          const double gap = e.t - last[k];
          max_gap[k] = std::max(max_gap[k], gap);
          if (gap > settings.continuous_s) gap_sum[k] += gap, ++gaps[k];
        }
        last[k] = e.t;
        ++count[k];
      }
    }
    for (std::size_t k = 0; k < m; ++k) {
      out.observations[begin + k] = count[k];
      if (count[k] == 0) continue;
      // The schedule repeats with the horizon: the gap from the last observation round to the first.
      const double wrap = first[k] + horizon - last[k];
      double longest = std::max(max_gap[k], wrap);
      if (wrap > settings.continuous_s) gap_sum[k] += wrap, ++gaps[k];
      out.revisit_s[begin + k] = static_cast<float>(longest);
      out.mean_gap_s[begin + k] = gaps[k] ? static_cast<float>(gap_sum[k] / gaps[k]) : 0.0f;
    }
  });
  return out;
}

RevisitSummary summarize_revisit(const Target& target, const RevisitResult& result) {
  RevisitSummary s;
  std::vector<std::size_t> seen;
  double total = 0.0, seen_area = 0.0, mean = 0.0, mean_gap = 0.0;
  for (std::size_t i = 0; i < target.size(); ++i) {
    total += target.area_m2[i];
    if (!std::isfinite(result.revisit_s[i])) continue;
    seen.push_back(i);
    seen_area += target.area_m2[i];
    mean += target.area_m2[i] * result.revisit_s[i];
    mean_gap += target.area_m2[i] * result.mean_gap_s[i];
  }
  if (seen.empty() || !(seen_area > 0.0)) return s;
  s.seen_share = seen_area / total;
  s.mean_s = mean / seen_area;
  s.mean_gap_s = mean_gap / seen_area;
  std::stable_sort(seen.begin(), seen.end(),
                   [&](std::size_t a, std::size_t b) { return result.revisit_s[a] < result.revisit_s[b]; });
  s.max_s = result.revisit_s[seen.back()];
  // Area-weighted quantile: the least value whose cumulative area reaches q of the seen area.
  auto quantile = [&](double q) {
    double acc = 0.0;
    for (std::size_t i : seen) {
      acc += target.area_m2[i];
      if (acc >= q * seen_area * (1.0 - 1e-12)) return static_cast<double>(result.revisit_s[i]);
    }
    return s.max_s;
  };
  s.p50_s = quantile(0.5);
  s.p95_s = quantile(0.95);
  return s;
}

double revisited_within_share(const Target& target, const RevisitResult& result, double within_s) {
  double total = 0.0, within = 0.0;
  for (std::size_t i = 0; i < target.size(); ++i) {
    total += target.area_m2[i];
    if (result.revisit_s[i] <= within_s) within += target.area_m2[i];
  }
  return total > 0.0 ? within / total : 0.0;
}

}  // namespace vantage::coverage
