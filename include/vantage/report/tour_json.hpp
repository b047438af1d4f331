#pragma once
/// tour.json, the result of `vantage plan tour`: one record type, its writer and its reader (used
/// by the command and by `vantage report`). Keys in the README.
#include <optional>
#include <string>
#include <vector>

#include "vantage/core/types.hpp"
#include "vantage/coverage/line_of_sight.hpp"
#include "vantage/coverage/return_to_home.hpp"

namespace vantage::report {

/// One Dubins leg of the tour.
struct TourLegRow {
  std::string word;  ///< LSL, RSR, …
  double length_m = 0.0;
};

/// One method's tour in a --compare run (the paper's Table 1 columns and more).
struct TourComparisonRow {
  std::string method;
  double length_m = 0.0, straight_m = 0.0, arc_m = 0.0, flight_time_s = 0.0, seconds = 0.0;
  std::size_t turns = 0, sharp_turns = 0;
};

/// One aircraft's tour.
struct TourAircraftRow {
  std::size_t uav = 1;    ///< 1-based
  std::size_t count = 0;  ///< its waypoints
  double length_m = 0.0, straight_m = 0.0, arc_m = 0.0, flight_time_s = 0.0;
  std::size_t turns = 0, sharp_turns = 0;
  std::vector<std::size_t> order;    ///< 0-based input indices in flight order
  std::vector<double> headings_deg;  ///< at order[k], degrees clockwise from north
  std::vector<Vec2> passes;          ///< where order[k] is passed (≠ the waypoint within δ)
  std::vector<TourLegRow> legs;
  std::optional<double> coverage;  ///< of its own path alone (with several UAVs and a surface)
};

/// The whole result. With several aircraft the totals add up their tours (length, straight,
/// arcs, turns) except flight_time_s (also written as time_s), the longest tour's — the makespan:
/// the time until every waypoint has been passed once —, and coverage is the union of their
/// paths' (coverage_of says so).
struct TourRecord {
  std::string vehicle = "fixed-wing";
  std::string method;
  /// complete or stopped_at_budget (plan::planner_status_name): the worst of the aircraft's.
  std::string status = "complete";
  bool closed = true;
  std::size_t count = 0;  ///< waypoints
  std::size_t uavs = 1;
  double turn_radius_m = 0.0, speed_mps = 0.0, delta_m = 0.0;
  std::size_t headings = 0;
  std::size_t seed = 0;
  double length_m = 0.0, straight_m = 0.0, arc_m = 0.0;
  std::size_t turns = 0, sharp_turns = 0;
  double flight_time_s = 0.0;
  double seconds = 0.0;        ///< compute time of the method
  double total_seconds = 0.0;  ///< the whole command
  double etsp_length_m = 0.0;
  std::optional<double> lower_bound_m;
  /// The audit of the flown path (video along the densified path), when a surface was given.
  std::optional<double> coverage, covered_area_m2, target_area_m2, along_track_m;
  std::string coverage_of;  ///< what `coverage` is of (empty when not audited)
  std::size_t cameras = 0, unsafe_legs = 0;
  double step_m = 0.0;
  std::size_t path_points = 0;
  /// One per UAV; with one UAV its order, headings_deg, passes and legs are also written at
  /// the top level of tour.json.
  std::vector<TourAircraftRow> aircraft;
  std::vector<TourComparisonRow> comparison;  ///< --compare: every method, same waypoints
  std::vector<std::string> inputs, warnings;
  std::string note;  ///< e.g. no surface given, so no coverage audited; empty: none
};

/// Writes `record` as JSON, atomically, with the line of sight and the return to home along the
/// flown path when measured (`line_of_sight`, `rth`, `sight_legs`). Throws kIo naming the file.
void write_tour_json(const std::string& path, const TourRecord& record, const coverage::LineOfSight* los = nullptr,
                     const coverage::ReturnToHome* rth = nullptr);
/// Reads a tour.json; absent keys keep their defaults, a wrong type is a kInput error naming the
/// file and key.
TourRecord read_tour_json(const std::string& path);

}  // namespace vantage::report
