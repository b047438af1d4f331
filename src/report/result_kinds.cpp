#include "result_kinds.hpp"

#include <algorithm>

namespace vantage::report::detail {

const std::vector<ResultFile>& result_files() {
  static const std::vector<ResultFile> files = {
      {ResultKind::kAudit, "coverage.json", "audit"},
      {ResultKind::kOptimize, "optimize.json", "optimize"},
      {ResultKind::kWaypoints, "waypoints.json", "plan waypoints"},
      {ResultKind::kFillGaps, "fill_gaps.json", "fill-gaps"},
      {ResultKind::kTour, "tour.json", "tour"},
      {ResultKind::kTrajectory, "trajectory.json", "trajectory"},
      {ResultKind::kFleet, "fleet.json", "fleet"},
  };
  return files;
}

std::optional<ResultKind> result_kind(const std::string& file_name) {
  const auto& f = result_files();
  const auto it = std::find_if(f.begin(), f.end(), [&](const ResultFile& r) { return file_name.compare(r.file) == 0; });
  return it == f.end() ? std::nullopt : std::optional(it->kind);
}

std::string result_file_list() {
  const auto& f = result_files();
  std::string s;
  for (std::size_t k = 0; k < f.size(); ++k) s += (k == 0 ? "" : k + 1 == f.size() ? " or " : ", ") + std::string(f[k].file);
  return s;
}

const ResultFile& result_file(ResultKind kind) {
  const auto& f = result_files();
  return *std::find_if(f.begin(), f.end(), [&](const ResultFile& r) { return r.kind == kind; });
}

}  // namespace vantage::report::detail
