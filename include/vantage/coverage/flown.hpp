#pragma once
/// Planned vs flown: the plan's camera positions matched one for one to the photos taken, and
/// what the difference cost in coverage (the area the plan would have seen that the photos miss).
#include <cstddef>
#include <cstdint>
#include <optional>
#include <vector>

#include "vantage/camera/frustum.hpp"
#include "vantage/core/types.hpp"
#include "vantage/coverage/result.hpp"
#include "vantage/coverage/target.hpp"

namespace vantage::coverage {

/// Default of --match-distance: a consumer drone's GPS is good to a few metres and a trigger
/// fires within a few tenths of a second (~1–3 m at survey speeds); 5 m matches those and
/// stays below the photo spacing of any mapping plan (overlap ≥ 60 % puts photos ≥ 10 m apart at 50 m).
inline constexpr double kDefaultMatchDistance_m = 5.0;

/// A planned camera and the photo matched to it.
struct FlownMatch {
  std::size_t planned = 0, photo = 0;
  double offset_m = 0.0;                        ///< 3-D distance photo − planned
  double horizontal_m = 0.0, vertical_m = 0.0;  ///< its horizontal length and z difference (photo above: positive)
  double yaw_deviation_deg = 0.0;               ///< photo yaw − planned yaw, wrapped to (−180, 180]
  double pitch_deviation_deg = 0.0;             ///< photo gimbal pitch − planned
};

/// Pairs each planned camera with at most one photo within `max_distance_m` (3-D): the closest
/// pairs first (ties by planned then photo index), so the result does not depend on the order the
/// photos were found in. Returns the matches by planned index. O(P·F log(P·F)).
std::vector<FlownMatch> match_photos(const std::vector<Vec3>& planned, const std::vector<Vec3>& photos, double max_distance_m);

struct FlownComparison {
  double match_distance_m = kDefaultMatchDistance_m;
  double coverage_planned = 0.0, coverage_flown = 0.0;  ///< area shares of the same target
  double lost_area_m2 = 0.0;                            ///< seen by the plan's cameras, by no photo
  double gained_area_m2 = 0.0;                          ///< seen by a photo, by none of the plan's cameras
  std::vector<std::size_t> missing_photos;              ///< planned cameras with no photo
  std::vector<std::size_t> extra_photos;                ///< photos matched to no planned camera
  std::vector<FlownMatch> matches;                      ///< by planned index, with the attitudes' deviations
  std::vector<Vec3> planned_cameras;                    ///< the plan's camera positions, local frame
  /// Per sample: seen by the plan and not by the photos (the holes the flight opened).
  std::vector<std::uint8_t> lost;
  /// Per sample: how many of the plan's cameras see it (the planned heatmap beside the flown one).
  std::vector<std::uint32_t> planned_count;
};

/// Compares two kernel results over one target: `planned` (of cameras `planned_poses`) and
/// `flown` (of `photo_poses`). Attitude deviations compare the resolved attitudes. O(samples + P·F).
FlownComparison compare_flown(const Target& target, const CoverageResult& planned, const CoverageResult& flown,
                              const std::vector<Vec3>& planned_cameras, const std::vector<camera::PoseRecord>& planned_poses,
                              const std::vector<Vec3>& photo_cameras, const std::vector<camera::PoseRecord>& photo_poses,
                              double match_distance_m);

}  // namespace vantage::coverage
