#pragma once
/// The camera block of waypoints.json and fill_gaps.json ("camera": fov and quality limits).
#include <optional>

#include "vantage/coverage/visibility.hpp"

namespace vantage::report {

struct CameraRecord {
  double fov_deg = 90.0;
  std::optional<double> max_range_m;  ///< null in JSON when there is no limit
  std::optional<double> max_gsd_cm;
  double max_incidence_deg = 90.0;
};

/// The record of the options a kernel traced with.
CameraRecord camera_record(const coverage::VisibilityOptions& options);

}  // namespace vantage::report
