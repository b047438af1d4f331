#pragma once
/// waypoints.json, the result of `vantage plan waypoints`: one record type, its one writer and
/// its one reader (used by the command and by `vantage report`). Keys in the README.
#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "vantage/core/types.hpp"
#include "vantage/plan/waypoint_planning.hpp"
#include "vantage/report/camera_record.hpp"

namespace vantage::report {

/// One generated waypoint with its audited areas.
struct WaypointRow {
  Vec3 position = Vec3::Zero();
  double seen_area_m2 = 0.0;
  double unique_area_m2 = 0.0;
};

struct WaypointsRecord {
  std::size_t count = 0;
  std::string method;
  std::optional<double> bound;  ///< Kershner lower bound (lattice) or Algorithm 1's upper bound
  std::string bound_kind;       ///< "kershner_lower", "algorithm1_upper" or empty
  double coverage = 0.0, covered_area_m2 = 0.0, target_area_m2 = 0.0, uncovered_area_m2 = 0.0;
  std::size_t hole_count = 0;
  double route_length_m = 0.0;
  std::string status, status_message;
  double seconds = 0.0, planning_seconds = 0.0;
  std::size_t samples = 0;
  double resolution_m = 0.0;
  CameraRecord camera;
  double zmin_m = 0.0, zmax_m = 0.0;
  std::uint64_t seed = 0;
  std::vector<std::string> inputs;
  std::size_t obstacles = 0;
  std::size_t waypoints_below_surface = 0;
  std::optional<plan::AltitudeRefinement> altitude_optimizer;  ///< --optimize-altitudes
  /// The method's own figures ("details"): numbers, texts, number lists.
  std::vector<std::pair<std::string, double>> detail_numbers;
  std::vector<std::pair<std::string, std::string>> detail_texts;
  std::vector<std::pair<std::string, std::vector<double>>> detail_lists;
  std::vector<std::string> warnings;
  std::vector<WaypointRow> waypoints;
};

/// Writes `record` as JSON, atomically. Throws kIo naming the file.
void write_waypoints_json(const std::string& path, const WaypointsRecord& record);
/// Reads a waypoints.json. Keys that are absent keep their defaults; malformed JSON or a key of
/// the wrong type is a kInput error naming the file and key.
WaypointsRecord read_waypoints_json(const std::string& path);

}  // namespace vantage::report
