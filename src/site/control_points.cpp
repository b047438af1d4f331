#include "vantage/site/control_points.hpp"

#include <fmt/format.h>

#include "vantage/core/error.hpp"
#include "vantage/io/control_points.hpp"

namespace vantage::site {

std::vector<PlacedControlPoint> load_control_points(const std::string& path, const std::string& crs, const Site& site) {
  const std::vector<io::ControlPoint> points = io::read_control_points(path);
  std::vector<Vec2> xy;
  xy.reserve(points.size());
  for (const auto& p : points) xy.emplace_back(p.x, p.y);
  double z_shift = 0.0;  // the input's vertical datum to local z
  if (!crs.empty()) {
    const io::Georeference* g = site.georeference();
    if (!g) throw_usage_error("`gcps_crs` needs the site's georeference (`crs`/`origin` or a <mesh>.georef.json sidecar)");
    xy = g->local_from_other_crs(crs, xy);
    z_shift = g->local_from_crs(Vec3::Zero()).z();
  }
  const auto [lo, hi] = site.area.bounds();
  std::vector<PlacedControlPoint> out;
  out.reserve(points.size());
  for (std::size_t k = 0; k < points.size(); ++k) {
    const auto& p = points[k];
    const Vec2& q = xy[k];
    const long line = static_cast<long>(p.line);
    if (!(q.x() >= lo.x() && q.x() <= hi.x() && q.y() >= lo.y() && q.y() <= hi.y()))
      throw_input_error(
          path, line,
          fmt::format("control point '{}' at ({:.2f}, {:.2f}) lies outside the site (x {:.2f}..{:.2f}, y {:.2f}..{:.2f}){}", p.id,
                      q.x(), q.y(), lo.x(), hi.x(), lo.y(), hi.y(), crs.empty() ? "; in another CRS? (`gcps_crs`)" : ""));
    const auto top = site.scene.top_surface(q.x(), q.y());
    if (!top) throw_input_error(path, line, "control point '" + p.id + "' has no surface under it");
    PlacedControlPoint c;
    c.id = p.id;
    c.z_from_surface = !p.z;
    c.position = Vec3(q.x(), q.y(), p.z ? *p.z + z_shift : top->position.z());
    c.above_surface_m = c.position.z() - top->position.z();
    c.normal = top->normal.z() < 0 ? Vec3(-top->normal) : top->normal;
    out.push_back(std::move(c));
  }
  return out;
}

}  // namespace vantage::site
