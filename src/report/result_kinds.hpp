#pragma once
// Private: the result files `vantage report` reads, by kind. The one place a file name becomes a
// kind: everything after it (sections, siblings, the order on the page) goes by the kind (a test
// scans src/report/ for result file names compared as strings).
#include <optional>
#include <string>
#include <vector>

namespace vantage::report::detail {

enum class ResultKind { kAudit, kOptimize, kWaypoints, kFillGaps, kTour, kTrajectory, kFleet };

struct ResultFile {
  ResultKind kind;
  const char* file;   ///< its file name, e.g. "coverage.json"
  const char* label;  ///< what the page calls it, e.g. "audit"
};

/// Every result file, in the order of their sections within one folder (a result first, its fleet after it).
const std::vector<ResultFile>& result_files();
/// The kind of a file named `file_name`; nullopt for any other file.
std::optional<ResultKind> result_kind(const std::string& file_name);
/// "coverage.json, optimize.json, … or fleet.json", for the message of a folder without any.
std::string result_file_list();
/// The entry of `kind`.
const ResultFile& result_file(ResultKind kind);

}  // namespace vantage::report::detail
