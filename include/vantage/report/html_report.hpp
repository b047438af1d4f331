#pragma once
/// An HTML summary of a directory of vantage results: every coverage.json (audit),
/// optimize.json and waypoints.json found under it, with their key numbers and images.
#include <string>

namespace vantage::report {

/// Scans `dir` recursively and writes `dir/index.html` (atomically). Image paths are relative,
/// so the directory can be moved or served as is. Returns the number of result files found.
/// Throws vantage::Error when `dir` does not exist or holds no result.
std::size_t write_html_report(const std::string& dir, const std::string& title);

}  // namespace vantage::report
