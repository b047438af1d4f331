#pragma once
/// Private to the coverage heatmap: the classes its legend shows. A map whose multiplicity legend
/// has one class holding nearly every target cell ("seen by 8+ cameras" 99.9 %) says nothing but
/// "covered"; it then shows what still varies: the counts in doubling bins, or the best GSD.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "vantage/report/heatmap.hpp"

namespace vantage::report::detail {

/// A legend class holding at least this share of the target cells makes the map switch (the
/// issue's "almost everything"; below it the other classes still cover a visible tenth).
inline constexpr double kDominantClassShare = 0.9;
/// GSD bins when the map switches to GSD: six quantile bins, as many as a reader tells apart on
/// the viridis ramp next to the never-seen colour.
inline constexpr int kGsdBins = 6;

/// What the map's colours show.
enum class MapQuantity { kCount, kCountDoubling, kGsd };

/// The legend classes after the switch.
struct MapClasses {
  MapQuantity quantity = MapQuantity::kCount;
  std::vector<std::uint32_t> bin;  ///< per sample: 0 never seen, else 1 … labels.size()
  std::vector<std::string> labels;
  std::string heading;
  std::vector<std::string> notes;  ///< what the standard legend would have shown, and why not
  /// A reduced map's (tiled audit's) full-raster cells per bin, [0] never seen; empty otherwise.
  std::vector<std::uint64_t> full_histogram;
};

/// Target cells per class of the standard multiplicity legend (1 … 7, 8+), [0] never seen:
/// of the map's raster, or of the full raster when `in.full_count_histogram` is given.
std::vector<std::uint64_t> count_class_cells(const HeatmapInput& in);

/// The doubling bin of a count: 0 → 0, 1 → 1, 2–3 → 2, 4–7 → 3, … 128+ → 8.
std::uint32_t doubling_bin(std::uint32_t count);

/// The classes to draw when the multiplicity legend has a class with ≥ kDominantClassShare of
/// the target cells and something splits it: the counts in doubling bins when that brings every
/// class below the share, else the best GSD (`in.gsd_cm`, finite for every seen sample) when that
/// does, else doubling bins when they at least lower the largest share. nullopt: keep the
/// standard legend (no dominant class, binned values of another kind, or nothing varies).
/// O(samples log samples).
std::optional<MapClasses> split_dominant_class(const HeatmapInput& in);

}  // namespace vantage::report::detail
