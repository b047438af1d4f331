#pragma once
// Private to the report: a raster target grown by whole "outside" cells so that a map shows the
// whole flown path (turns at the edge of the area swing out of it), with the hillshade grown too.
#include <optional>
#include <vector>

#include "vantage/core/types.hpp"
#include "vantage/coverage/target.hpp"

namespace vantage::report::detail {

struct PaddedMap {
  coverage::Target target;                  ///< the grown raster (samples unchanged)
  std::optional<std::vector<float>> shade;  ///< the hillshade of the grown raster, when asked
};

/// `t` grown to hold every point of `path` (XY) and a 2 % margin; `shade` (per cell of `t`, or
/// empty) is grown with 1 (no shading) in the new cells.
PaddedMap pad_to_path(const coverage::Target& t, const std::vector<Vec2>& path, const std::vector<float>* shade);

}  // namespace vantage::report::detail
