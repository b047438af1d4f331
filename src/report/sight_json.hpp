#pragma once
// Private: coverage.json's line-of-sight and return-to-home records (coverage_json.cpp writes
// them, the HTML report reads them back by these keys).
#include <nlohmann/json.hpp>

#include "vantage/coverage/line_of_sight.hpp"
#include "vantage/coverage/return_to_home.hpp"

namespace vantage::report::detail {

/// los_share, los_lost_m, max_distance_m, … of one leg, added to its legs[] entry.
void add_leg_sight(nlohmann::ordered_json& leg, const coverage::LegSight& sight, bool pilots, bool radios);
/// The `line_of_sight` record: observers, antennas, totals, where the VLOS distance is exceeded.
nlohmann::ordered_json line_of_sight_json(const coverage::LineOfSight& los);
/// The `rth` record: home, the altitude and behaviour, unsafe share, the worst point, the minimum safe altitude.
nlohmann::ordered_json rth_json(const coverage::ReturnToHome& rth);
/// A tour's or a trajectory's: `line_of_sight` and `rth` when measured, and `sight_legs`, one
/// entry per leg of the flown path(s) (every aircraft's legs one after the other): leg, from, to,
/// length_m and add_leg_sight's keys.
void put_path_sight(nlohmann::ordered_json& j, const coverage::LineOfSight* los, const coverage::ReturnToHome* rth);

}  // namespace vantage::report::detail
