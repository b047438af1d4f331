#pragma once
/// The files of a fleet on persistent surveillance, written by `plan tour` and `plan trajectory`
/// for any --uavs: fleet.json (the aircraft, their separation and the revisit summary),
/// revisit.png (the revisit interval per cell, same map frame as coverage.png) and, with a
/// georeference, revisit.tif.
#include <optional>
#include <string>
#include <vector>

#include "vantage/coverage/revisit.hpp"
#include "vantage/coverage/target.hpp"
#include "vantage/io/staged_directory.hpp"
#include "vantage/site/site.hpp"

namespace vantage::report {

/// One aircraft of fleet.json.
struct FleetAircraftRecord {
  std::size_t uav = 1;                  ///< 1-based
  std::vector<std::size_t> waypoints;   ///< 0-based input indices in flight order
  double period_s = 0.0;                ///< one loop
  double start_offset_s = 0.0;          ///< how far along its loop it starts
  double length_m = 0.0, time_s = 0.0;  ///< of its loop
};

/// One point of the --max-uavs curve.
struct FleetCurvePoint {
  std::size_t uavs = 1;
  std::string mode;
  double p95_s = 0.0;
};

/// What fleet.json holds.
struct FleetRecord {
  std::size_t uavs = 1;
  std::string mode;  ///< spaced or partition
  /// complete or stopped_at_budget: the worst of the planned loops' (plan::planner_status_name).
  std::string status = "complete";
  std::vector<FleetAircraftRecord> aircraft;
  std::optional<double> min_separation_m;  ///< null for one aircraft
  double horizon_s = 0.0;
  coverage::RevisitSummary revisit;
  std::optional<double> revisit_within_s, revisited_within_share;
  std::vector<FleetCurvePoint> curve;        ///< --max-uavs: K → p95 revisit
  std::optional<std::size_t> smallest_uavs;  ///< --max-uavs: the smallest K meeting --revisit
};

struct FleetFiles {
  const site::Site* site = nullptr;
  const coverage::Target* target = nullptr;
  const coverage::RevisitResult* revisit = nullptr;
  FleetRecord record;
};

/// Writes fleet.json, revisit.png (a raster target) and revisit.tif (a raster target of a
/// georeferenced site) into `out` (staged). Throws vantage::Error on I/O failures.
void write_fleet_files(io::StagedDirectory& out, const FleetFiles& files);

/// Reads a fleet.json (the keys write_fleet_files writes, through the same tables); absent keys
/// keep their defaults, a malformed file or a key of the wrong type is a kInput error naming the
/// file and key.
FleetRecord read_fleet_json(const std::string& path);

/// Upper edges (seconds) of the revisit colour bins: 1, 2 or 5 × 10^k steps, at most 7 bins,
/// up to `max_s`. Empty for max_s ≤ 0 or not finite.
std::vector<double> revisit_bin_edges(double max_s);
/// The bin (1 … edges.size()) of a revisit interval on those edges; 0 when not finite (never seen).
std::uint32_t revisit_bin(float revisit_s, const std::vector<double>& edges);

}  // namespace vantage::report
