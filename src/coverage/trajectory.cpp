#include "vantage/coverage/trajectory.hpp"

#include <fmt/format.h>

#include <cmath>

#include "vantage/core/budget.hpp"
#include "vantage/core/error.hpp"

namespace vantage::coverage {

std::vector<Vec3> along_track_positions(const std::vector<Vec3>& wps, double step_m, bool closed, const Budget& budget) {
  if (!(step_m > 0.0) || !std::isfinite(step_m)) throw_usage_error("`along_track_m` step must be a positive number of metres");
  std::vector<Vec3> out;
  if (wps.empty()) return out;
  const std::size_t legs = closed && wps.size() > 1 ? wps.size() : wps.size() - 1;
  // Count first: a 1e-6 m step over a kilometre is a billion cameras.
  double total = 1.0;
  for (std::size_t l = 0; l < legs; ++l) total += std::ceil((wps[(l + 1) % wps.size()] - wps[l]).norm() / step_m - 1e-9);
  // A camera position, its visibility record and its row in the outputs.
  budget.check_memory(total * 64.0, fmt::format("`along_track_m` {:g} m: {:.3g} camera positions", step_m, total));
  out.reserve(static_cast<std::size_t>(total));
  out.push_back(wps[0]);
  for (std::size_t l = 0; l < legs; ++l) {
    const Vec3& a = wps[l];
    const Vec3& b = wps[(l + 1) % wps.size()];
    const double len = (b - a).norm();
    // Evenly spaced, no farther apart than step_m (to 1e-6 of a step: a leg read from lat/lon
    // is a whole number of steps only to ~10 µm), ending exactly on the waypoint.
    const auto pieces = static_cast<std::size_t>(std::ceil(len / step_m - 1e-6));
    for (std::size_t k = 1; k <= pieces; ++k) out.push_back(a + (b - a) * (static_cast<double>(k) / pieces));
  }
  return out;
}

}  // namespace vantage::coverage
