#pragma once
// Private: the audit page's line-of-sight and return-to-home parts (html_report.cpp), read from
// coverage.json's `line_of_sight`, `rth` and legs[] keys (sight_json.cpp writes them).
#include <string>
#include <vector>

#include "html_page.hpp"

namespace vantage::report::detail {

/// Adds the verdict's parts ("line of sight lost on 2 of 16 legs", "RTH at 40 m unsafe …") and
/// clears `ok` when the line of sight is lost, the VLOS range exceeded or the return unsafe.
/// `legs`: the audit's number of legs (its "legs" as the page read them hold only some).
void sight_verdict(const json& coverage, std::size_t legs, std::vector<std::string>& parts, bool& ok);
/// Key figures: line of sight kept, the RTH verdict.
void sight_tiles(const json& coverage, std::vector<Tile>& tiles);
/// The per-leg table of line of sight and the return-to-home paragraph; "" without either record.
/// `legs_key`: where the per-leg entries are (coverage.json's "legs", a tour's or a trajectory's
/// "sight_legs").
std::string sight_html(const json& coverage, const char* legs_key = "legs");

}  // namespace vantage::report::detail
