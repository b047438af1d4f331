// The legend classes of a coverage heatmap, and the switch away from a class holding everything.
#include "report/heatmap_classes.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "report/heatmap_render.hpp"

namespace vantage::report::detail {

namespace {

constexpr std::uint32_t kDoublingBins = 8;  // 1, 2-3, … 64-127, 128+: as many as the count ramp has colours

std::string doubling_label(std::uint32_t bin) {
  if (bin == 1) return "seen by 1 camera";
  const std::uint32_t lo = 1u << (bin - 1);
  if (bin == kDoublingBins) return fmt::format("seen by {}+ cameras", lo);
  return fmt::format("seen by {}-{} cameras", lo, 2 * lo - 1);
}

// Share of the largest seen class (index ≥ 1) of `cells` ([0] never seen) among all of them.
double largest_seen_share(const std::vector<std::uint64_t>& cells, std::size_t* which = nullptr) {
  std::uint64_t total = 0, best = 0;
  for (std::size_t k = 0; k < cells.size(); ++k) {
    total += cells[k];
    if (k >= 1 && cells[k] > best) {
      best = cells[k];
      if (which) *which = k;
    }
  }
  return total == 0 ? 0.0 : double(best) / double(total);
}

// Target cells of the map's raster per bin of `bin_of(sample)`.
template <class BinOf>
std::vector<std::uint64_t> cells_per_bin(const coverage::Target& t, std::size_t bins, BinOf bin_of) {
  std::vector<std::uint64_t> cells(bins + 1, 0);
  for (std::size_t c = 0; c < t.cell_state.size(); ++c)
    if (t.cell_state[c] == coverage::CellState::kTarget) ++cells[bin_of(std::size_t(t.cell_sample[c]))];
  return cells;
}

// Upper edges of the GSD bins: the seen target cells' GSD quantiles, rounded to two significant
// digits (a legend of "1.234567 cm" reads worse than "1.2 cm"), ascending and distinct.
std::vector<double> gsd_edges(std::vector<float> seen) {
  std::sort(seen.begin(), seen.end());
  std::vector<double> edges;
  for (int k = 1; k < kGsdBins; ++k) {
    const double q = seen[std::min(seen.size() - 1, std::size_t(double(seen.size()) * k / kGsdBins))];
    if (!(q > 0.0)) continue;
    const double p = std::pow(10.0, std::floor(std::log10(q)) - 1.0);
    const double e = std::round(q / p) * p;
    if (edges.empty() || e > edges.back() * (1.0 + 1e-9)) edges.push_back(e);
  }
  return edges;
}

std::uint32_t gsd_bin(double g, const std::vector<double>& edges) {
  std::uint32_t b = 1;
  while (b <= edges.size() && g > edges[b - 1]) ++b;
  return b;
}

std::vector<std::string> gsd_labels(const std::vector<double>& edges) {
  std::vector<std::string> labels;
  for (std::size_t b = 0; b <= edges.size(); ++b) {
    if (b == 0) labels.push_back(fmt::format("best GSD <= {:g} cm", edges[0]));
    else if (b == edges.size()) labels.push_back(fmt::format("best GSD > {:g} cm", edges[b - 1]));
    else labels.push_back(fmt::format("best GSD {:g}-{:g} cm", edges[b - 1], edges[b]));
  }
  return labels;
}

// The map shown in GSD bins, when every seen target sample has a finite GSD and the bins split
// the cells; nullopt otherwise.
std::optional<MapClasses> gsd_classes(const HeatmapInput& in) {
  const coverage::Target& t = *in.target;
  if (in.gsd_cm.size() != t.size() || !in.full_count_histogram.empty()) return std::nullopt;
  std::vector<float> seen;
  for (std::size_t c = 0; c < t.cell_state.size(); ++c) {
    if (t.cell_state[c] != coverage::CellState::kTarget) continue;
    const std::size_t s = std::size_t(t.cell_sample[c]);
    if (in.count[s] == 0) continue;
    if (!std::isfinite(in.gsd_cm[s])) return std::nullopt;  // seen without optics: no GSD to show
    seen.push_back(in.gsd_cm[s]);
  }
  if (seen.empty()) return std::nullopt;
  const std::vector<double> edges = gsd_edges(std::move(seen));
  if (edges.empty()) return std::nullopt;
  MapClasses m;
  m.quantity = MapQuantity::kGsd;
  m.bin.resize(t.size());
  for (std::size_t s = 0; s < t.size(); ++s) m.bin[s] = in.count[s] == 0 ? 0 : gsd_bin(in.gsd_cm[s], edges);
  m.labels = gsd_labels(edges);
  m.heading = "Best GSD (cm/px)";
  return m;
}

MapClasses doubling_classes(const HeatmapInput& in) {
  MapClasses m;
  m.quantity = MapQuantity::kCountDoubling;
  m.bin.resize(in.count.size());
  for (std::size_t s = 0; s < in.count.size(); ++s) m.bin[s] = doubling_bin(in.count[s]);
  std::uint32_t top = 1;
  for (std::uint32_t b : m.bin) top = std::max(top, b);
  if (!in.full_count_histogram.empty()) {
    // A reduced map draws each block's least count: the full raster's largest bin may be higher.
    m.full_histogram.assign(kDoublingBins + 1, 0);
    for (std::size_t k = 0; k < in.full_count_histogram.size(); ++k) {
      const std::uint32_t b = doubling_bin(std::uint32_t(std::min<std::size_t>(k, UINT32_MAX)));
      m.full_histogram[b] += in.full_count_histogram[k];
      if (in.full_count_histogram[k] > 0) top = std::max(top, b);
    }
    m.full_histogram.resize(std::size_t(top) + 1);
  }
  for (std::uint32_t b = 1; b <= top; ++b) m.labels.push_back(doubling_label(b));
  m.heading = "Coverage (doubling bins)";
  return m;
}

// The classes' cells of a switched map, [0] never seen.
std::vector<std::uint64_t> class_cells(const HeatmapInput& in, const MapClasses& m) {
  if (!m.full_histogram.empty()) return m.full_histogram;
  return cells_per_bin(*in.target, m.labels.size(), [&](std::size_t s) { return m.bin[s]; });
}

}  // namespace

std::uint32_t doubling_bin(std::uint32_t count) {
  if (count == 0) return 0;
  std::uint32_t b = 1;
  while (b < kDoublingBins && count >= (2u << (b - 1))) ++b;
  return b;
}

std::vector<std::uint64_t> count_class_cells(const HeatmapInput& in) {
  const auto bin_of = [](std::uint64_t count) {
    return std::size_t(std::min<std::uint64_t>(count, std::uint64_t(kMaxCountBins)));
  };
  if (!in.full_count_histogram.empty()) {
    std::vector<std::uint64_t> cells(kMaxCountBins + 1, 0);
    for (std::size_t k = 0; k < in.full_count_histogram.size(); ++k) cells[bin_of(k)] += in.full_count_histogram[k];
    return cells;
  }
  return cells_per_bin(*in.target, kMaxCountBins, [&](std::size_t s) { return bin_of(in.count[s]); });
}

std::optional<MapClasses> split_dominant_class(const HeatmapInput& in) {
  if (!in.bin_labels.empty()) return std::nullopt;  // binned values of another kind (revisit)
  std::size_t dominant = 0;
  const double share = largest_seen_share(count_class_cells(in), &dominant);
  if (share < kDominantClassShare) return std::nullopt;
  const CountBins standard = make_count_bins(std::uint32_t(kMaxCountBins) + 1);  // for the dominant class's label
  const std::string was = fmt::format("'{}' held {:.1f} % of the target:", standard.label(int(dominant)), 100.0 * share);
  MapClasses doubling = doubling_classes(in);
  const double doubling_share = largest_seen_share(class_cells(in, doubling));
  std::optional<MapClasses> chosen;
  if (doubling_share < kDominantClassShare) {
    chosen = std::move(doubling);
  } else if (auto gsd = gsd_classes(in); gsd && largest_seen_share(class_cells(in, *gsd)) < kDominantClassShare) {
    chosen = std::move(gsd);
  } else if (doubling_share < share - 1e-12) {
    chosen = std::move(doubling);
  }
  if (!chosen) return std::nullopt;
  chosen->notes = {was, chosen->quantity == MapQuantity::kGsd ? "colours show the best GSD instead"
                                                              : "colours show doubling bins of it instead"};
  return chosen;
}

}  // namespace vantage::report::detail
