#pragma once
// Private: the line of sight and the return to home of a tour's or a trajectory's flown path on
// its map (the audit draws its straight legs itself, audit_files.cpp).
#include <vector>

#include "vantage/coverage/path_sight.hpp"
#include "vantage/report/heatmap.hpp"

namespace vantage::report::detail {

/// Adds to `hm` the flown paths by line of sight (each leg cut where its lost stretches begin and
/// end; stretches of one state drawn as one curved piece), the pilots and antennas, and the worst
/// return-to-home point as a warning when it is unsafe. Either record may be null. O(points).
void add_path_sight(HeatmapInput& hm, const std::vector<coverage::FlownPath>& paths, const coverage::LineOfSight* los,
                    const coverage::ReturnToHome* rth);

/// The pilots and antennas as observers, and the worst return-to-home point as a warning when the
/// return is unsafe from somewhere. Either record may be null.
void add_sight_markers(HeatmapInput& hm, const coverage::LineOfSight* los, const coverage::ReturnToHome* rth);

}  // namespace vantage::report::detail
