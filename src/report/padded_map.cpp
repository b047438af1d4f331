#include "padded_map.hpp"

#include <algorithm>
#include <cmath>

namespace vantage::report::detail {

PaddedMap pad_to_path(const coverage::Target& t, const std::vector<Vec2>& path, const std::vector<float>* shade) {
  double xmin = t.x0, ymin = t.y0, xmax = t.x0 + t.nx * t.resolution_m, ymax = t.y0 + t.ny * t.resolution_m;
  for (const Vec2& p : path) {
    xmin = std::min(xmin, p.x()), xmax = std::max(xmax, p.x());
    ymin = std::min(ymin, p.y()), ymax = std::max(ymax, p.y());
  }
  const double r = t.resolution_m;
  const double margin = 0.02 * std::max(xmax - xmin, ymax - ymin);
  const int left = int(std::ceil((t.x0 - xmin + margin) / r)), bottom = int(std::ceil((t.y0 - ymin + margin) / r));
  const int right = int(std::ceil((xmax + margin - (t.x0 + t.nx * r)) / r));
  const int top = int(std::ceil((ymax + margin - (t.y0 + t.ny * r)) / r));
  PaddedMap out;
  coverage::Target& g = out.target;
  g = t;
  g.nx = t.nx + left + right;
  g.ny = t.ny + bottom + top;
  g.x0 = t.x0 - left * r;
  g.y0 = t.y0 - bottom * r;
  g.cell_state.assign(std::size_t(g.nx) * std::size_t(g.ny), coverage::CellState::kOutside);
  g.cell_sample.assign(g.cell_state.size(), -1);
  auto moved = [&](std::size_t c) {
    return (c / std::size_t(t.nx) + std::size_t(bottom)) * std::size_t(g.nx) + c % std::size_t(t.nx) + std::size_t(left);
  };
  for (std::size_t c = 0; c < t.cell_state.size(); ++c) {
    g.cell_state[moved(c)] = t.cell_state[c];
    g.cell_sample[moved(c)] = t.cell_sample[c];
  }
  for (auto& c : g.cell)
    if (c >= 0) c = std::int32_t(moved(std::size_t(c)));
  if (shade && !shade->empty()) {
    out.shade = std::vector<float>(g.cell_state.size(), 1.0f);
    for (std::size_t c = 0; c < shade->size(); ++c) (*out.shade)[moved(c)] = (*shade)[c];
  }
  return out;
}

}  // namespace vantage::report::detail
