#pragma once
// Private: the audit page's reconstructability part (section_audit.cpp), read from coverage.json's
// `reconstruction` record (reconstruction_json.cpp writes it): "will these photos reconstruct?".
#include <string>
#include <vector>

#include "report_page.hpp"

namespace vantage::report::detail {

/// Adds the verdict's part ("reconstructable 92 % ≥ q 1.00, 1 block") and clears `ok` below 95 %
/// of the area at the target or with more than one block. Nothing without the record.
void reconstruction_verdict(const json& coverage, std::vector<std::string>& parts, bool& ok);
/// Key figures: share at target, p05, blocks.
void reconstruction_tiles(const json& coverage, std::vector<Tile>& tiles);
/// The map of q with the cameras labelled by block and the weak links marked, the views
/// histogram and the blocks' table; "" without the record.
std::string reconstruction_html(Page& page, const Result& r);

}  // namespace vantage::report::detail
