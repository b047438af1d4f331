#pragma once
/// Which photos see each ground control point: a GCP needs three to be measured (the rule of
/// photogrammetry packages: OpenDroneMap, Pix4D and Metashape ask for at least three per mark).
#include <cstddef>
#include <string>
#include <vector>

#include "vantage/coverage/audit.hpp"
#include "vantage/scene/scene.hpp"
#include "vantage/site/control_points.hpp"

namespace vantage::coverage {

inline constexpr std::size_t kMinControlPointPhotos = 3;

struct ControlPointView {
  std::string id;
  Vec3 position;                     ///< local frame
  double above_surface_m = 0.0;      ///< site::PlacedControlPoint's
  std::vector<std::size_t> cameras;  ///< indices of the audit's cameras that see it, ascending
  std::size_t photos() const { return cameras.size(); }
  bool ok() const { return photos() >= kMinControlPointPhotos; }
};

/// The audit's cameras, posed as the audit posed them, traced by the same kernel over a target of
/// these points (each with its surface's normal): a point's count is the audit's multiplicity at a
/// sample there. Parallel; identical on 1 or N threads.
std::vector<ControlPointView> control_point_views(const scene::Scene& scene, const Audit& audit,
                                                  const std::vector<site::PlacedControlPoint>& points,
                                                  const VisibilityOptions& visibility);

}  // namespace vantage::coverage
