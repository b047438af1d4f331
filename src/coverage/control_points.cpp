#include "vantage/coverage/control_points.hpp"

#include "vantage/coverage/visibility.hpp"

namespace vantage::coverage {

std::vector<ControlPointView> control_point_views(const scene::Scene& scene, const Audit& audit,
                                                  const std::vector<site::PlacedControlPoint>& points,
                                                  const VisibilityOptions& visibility) {
  std::vector<ControlPointView> out(points.size());
  if (points.empty()) return out;
  Target t;
  for (std::size_t k = 0; k < points.size(); ++k) {
    t.add_sample(points[k].position, points[k].normal, 1.0);
    out[k].id = points[k].id, out[k].position = points[k].position, out[k].above_surface_m = points[k].above_surface_m;
  }
  const VisibilityKernel kernel(scene, t, visibility);
  const VisibleSets sets = kernel.visible_sets(posed_cameras(audit));
  for (std::size_t c = 0; c < sets.cameras(); ++c)
    for (std::uint64_t k = sets.offsets[c]; k < sets.offsets[c + 1]; ++k) out[sets.ids[k]].cameras.push_back(c);
  return out;
}

}  // namespace vantage::coverage
