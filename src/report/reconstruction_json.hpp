#pragma once
// Private: coverage.json's `reconstruction` record (coverage_json.cpp writes it, the HTML
// report's reconstruction section reads it back by these keys).
#include <nlohmann/json.hpp>

#include <string>

#include "vantage/coverage/reachability.hpp"
#include "vantage/coverage/reconstruction.hpp"

namespace vantage::report::detail {

/// The `reconstruction` record: d_max and where it came from, the heuristic's constants and
/// bound, the target, the area-weighted statistics, the view graph's rule, blocks and weak links.
/// With `reach`: the unseen area unreachable from the flyable space and missed, and the test's limits.
nlohmann::ordered_json reconstruction_json(const coverage::Reconstruction& r, const std::string& dmax_source,
                                           const coverage::Reachability* reach = nullptr);

}  // namespace vantage::report::detail
