#pragma once
// Private: the typed reader of each result file from JSON already parsed, so that `vantage
// report` parses a file once (coverage.json with its long arrays cut while parsing) and reads it
// through the same key tables its writer writes with. read_<file>_json(path) is each of these
// over the parsed file. Errors name `path` (kInput, the key of the wrong type).
#include <nlohmann/json.hpp>

#include <string>

#include "vantage/report/coverage_json.hpp"
#include "vantage/report/fill_gaps_json.hpp"
#include "vantage/report/fleet_files.hpp"
#include "vantage/report/optimize_json.hpp"
#include "vantage/report/tour_json.hpp"
#include "vantage/report/trajectory_json.hpp"
#include "vantage/report/waypoints_json.hpp"

namespace vantage::report {

AuditSummary audit_summary_from_json(const nlohmann::json& j, const std::string& path);
OptimizeSummary optimize_summary_from_json(const nlohmann::json& j, const std::string& path);
WaypointsRecord waypoints_record_from_json(const nlohmann::json& j, const std::string& path);
FillGapsRecord fill_gaps_record_from_json(const nlohmann::json& j, const std::string& path);
TourRecord tour_record_from_json(const nlohmann::json& j, const std::string& path);
TrajectoryRecord trajectory_record_from_json(const nlohmann::json& j, const std::string& path);
FleetRecord fleet_record_from_json(const nlohmann::json& j, const std::string& path);

}  // namespace vantage::report
