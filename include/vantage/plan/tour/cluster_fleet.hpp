#pragma once
/// Several fixed-wing aircraft, each flying its own closed tour through a share of the clusters
/// of waypoints (paper Sec. 2.2.2 and 2.3.2, Fig. 6c: one UAV per disjoint area). The clusters
/// are the area's disjoint polygons when there are enough of them, else k-means clusters; they
/// are assigned to the aircraft so that the longest tour is as short as possible (min–max).
#include <cstddef>
#include <vector>

#include "vantage/core/types.hpp"
#include "vantage/plan/tour/plan_tour.hpp"

namespace vantage::plan::tour {

/// One aircraft's share and its tour (Tour::order holds input indices).
struct AircraftTour {
  std::vector<int> clusters;  ///< the clusters it flies
  PlannedTour planned;
};

struct ClusterFleet {
  std::vector<AircraftTour> aircraft;  ///< one per UAV
  std::vector<int> cluster_of;         ///< cluster of each input waypoint
  double longest_m = 0.0;              ///< the longest aircraft tour (what the min–max minimises)
  double seconds = 0.0;                ///< wall time of the whole planning
};

/// A tour through a single waypoint: one loiter circle at radius ρ through it (headed +x).
Tour loiter_tour(std::size_t waypoint, const Vec2& at, double turn_radius_m, const std::string& method);

/// Plans `uavs` ≥ 1 closed tours that together pass every waypoint once. Clusters:
/// params.cluster_of when it has at least `uavs` distinct labels, else k-means with
/// min(n, 4·uavs) clusters (seeded by params.seed). Assignment: longest-processing-time first
/// on each cluster's own tour length, then moves and swaps of clusters between the longest tour
/// and the others while the longest gets shorter. Each aircraft's tour is plan_tour over its
/// waypoints with their cluster labels (csa spirals within each cluster). Throws a usage error
/// naming --uavs when uavs < 1 or exceeds the waypoints. Deterministic. Cost: O(passes · C · K)
/// calls of plan_tour on a share of the waypoints.
ClusterFleet plan_cluster_fleet(const std::vector<Vec2>& points, int uavs, const TourParams& params);

}  // namespace vantage::plan::tour
