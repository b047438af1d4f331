#pragma once
/// fill_gaps.json, the result of `vantage plan fill-gaps`: its record, one writer, one reader.
#include <optional>
#include <string>
#include <vector>

#include "vantage/report/camera_record.hpp"

namespace vantage::report {

struct FillGapsRecord {
  std::size_t count_before = 0, added = 0, count = 0;
  double coverage_before = 0.0, coverage = 0.0, target_coverage = 0.0;
  std::string status;  ///< "already_met" or the set cover's status
  double reachable_coverage = 0.0;
  /// The area the plan left unseen: unreachable from any viewpoint a candidate could take (none
  /// aimed at it) and missed, with the test's limits (coverage/reachability.hpp); null without.
  std::optional<double> unreachable_area_m2, missed_area_m2;
  std::optional<double> reach_dmax_m, reach_zmin_m, reach_incidence_deg;
  std::size_t reach_rays = 0;
  double route_length_before_m = 0.0, route_length_m = 0.0;
  bool closed = false;
  std::size_t candidates = 0;
  std::vector<std::size_t> inserted_at;  ///< 0-based route positions of the added waypoints
  std::string objective = "coverage";    ///< "coverage" or "reconstructability" (--objective)
  // --objective reconstructability only (written only then): the q target, d_max, the audited
  // share of the target area at q ≥ target before and after, the share aimed at and why the
  // greedy stopped ("reached", "candidates_exhausted", "max_added", "stopped_at_budget").
  double recon_target = 0.0, recon_dmax_m = 0.0, recon_share_before = 0.0, recon_share = 0.0;
  std::string recon_status;
  CameraRecord camera;
  std::vector<std::string> inputs;
  double seconds = 0.0;
};

/// Writes `record` as JSON, atomically. Throws kIo naming the file.
void write_fill_gaps_json(const std::string& path, const FillGapsRecord& record);
/// Reads a fill_gaps.json; absent keys keep their defaults; a malformed file is a kInput error.
FillGapsRecord read_fill_gaps_json(const std::string& path);

}  // namespace vantage::report
