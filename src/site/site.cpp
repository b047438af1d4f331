#include "vantage/site/site.hpp"

#include <fmt/format.h>

#include <cmath>
#include <filesystem>

#include "vantage/core/error.hpp"
#include "vantage/io/area_geojson.hpp"
#include "vantage/io/mesh.hpp"
#include "vantage/site/footprint_scene.hpp"

namespace vantage::site {

namespace fs = std::filesystem;

void SiteInputs::validate() const {
  const bool surface = !meshes.empty() || !dem.empty() || !obstacles.empty();
  if (!surface && area.empty())
    throw_usage_error(
        "`area` is required without `mesh`, `dem` or `obstacles` (give the surface: `mesh` FILE and/or `dem` FILE)");
  if (up != "z" && up != "y") throw_usage_error("`up` must be z or y");
  if (!(scale > 0.0) || !std::isfinite(scale)) throw_usage_error("`scale` must be a positive number");
  if (!(ground_margin_m >= 0.0) || !std::isfinite(ground_margin_m))
    throw_usage_error("`ground_margin` must be 0 or positive metres");
  if (!(level_height_m > 0.0) || !std::isfinite(level_height_m))
    throw_usage_error("`level_height` must be a positive number of metres");
  if (resolution_m && !(*resolution_m > 0.0 && std::isfinite(*resolution_m)))
    throw_usage_error("`resolution` must be a positive number of metres");
  if (!origin.empty() && crs.empty()) throw_usage_error("`origin` needs `crs`");
  if (!origin.empty() && origin.size() != 2 && origin.size() != 3) throw_usage_error("`origin` takes E,N or E,N,U");
  for (double v : origin)
    if (!std::isfinite(v)) throw_usage_error("`origin` must be finite numbers");
  if (!area_crs.empty() && area.empty()) throw_usage_error("`area_crs` needs `area`");
}

io::SurfaceQuery Site::surface_query() const {
  const scene::Scene* s = &scene;
  return [s](double x, double y) -> std::optional<double> {
    const auto hit = s->top_surface(x, y);
    if (!hit) return std::nullopt;
    return hit->position.z();
  };
}

namespace {

// Bounds of the loaded mesh files (not the DEM or the prisms), empty without them.
Aabb3 load_meshes(const SiteInputs& in, Site& site) {
  Aabb3 all;
  io::MeshLoadOptions mo;
  mo.up = in.up == "y" ? io::UpAxis::kY : io::UpAxis::kZ;
  mo.scale = in.scale;
  mo.budget = in.budget;
  for (const auto& path : in.meshes) {
    auto r = io::load_mesh(path, mo);
    const Aabb3 b = r.mesh.bounds();
    std::string line = fmt::format("mesh {}: {} triangles", path, r.mesh.triangle_count());
    if (r.degenerate_dropped) line += fmt::format(" ({} degenerate dropped)", r.degenerate_dropped);
    line += fmt::format(", bounds x {:.2f}..{:.2f} y {:.2f}..{:.2f} z {:.2f}..{:.2f}", b.min.x(), b.max.x(), b.min.y(), b.max.y(),
                        b.min.z(), b.max.z());
    site.log.push_back(line);
    all.extend(b);
    site.degenerate_dropped += r.degenerate_dropped;
    site.inputs.push_back(path);
    site.mesh_first_face.push_back(static_cast<std::uint32_t>(site.mesh.triangles.size()));
    site.mesh.append(r.mesh);
    site.scene.add_mesh(std::move(r.mesh));
    site.terrain = true;  // the hillshade draws the buildings and slopes under the heatmap's colours
  }
  return all;
}

// A Y-up file (glTF, most game and CAD exports) read with z up stands on its side: its height is
// the y extent, and its ground spans x and z. Z-up sites are wider than they are tall, so a
// mesh whose smallest extent is y while z spans more than twice as much is likely lying down.
std::string up_axis_hint(const SiteInputs& in, const Aabb3& meshes) {
  if (in.up != "z" || meshes.empty()) return "";
  const Vec3 e = meshes.max - meshes.min;
  if (!(e.y() < e.x() && e.y() < e.z() && e.z() > 2.0 * e.y())) return "";
  return fmt::format("the mesh is Y-up? (its y spans {:.1f} m, its z {:.1f} m) try --up y", e.y(), e.z());
}

// An area whose bounds miss every surface cannot be sampled by any command: said here, with
// the likely cause, rather than later by the sampler.
void check_area_meets_surface(const Site& site, const std::string& hint) {
  const auto [lo, hi] = site.area.bounds();
  const Aabb3 s = site.scene.bounds();
  if (s.empty() || !lo.allFinite() || !hi.allFinite()) return;
  if (lo.x() <= s.max.x() && hi.x() >= s.min.x() && lo.y() <= s.max.y() && hi.y() >= s.min.y()) return;
  throw Error(
      ErrorCategory::kInput,
      fmt::format("the area of interest misses the surface: the area spans x {:.1f}..{:.1f} y {:.1f}..{:.1f}, the "
                  "surface x {:.1f}..{:.1f} y {:.1f}..{:.1f}{}",
                  lo.x(), hi.x(), lo.y(), hi.y(), s.min.x(), s.max.x(), s.min.y(), s.max.y(), hint.empty() ? "" : "; " + hint));
}

// Obstacles stand on the terrain: on the lowest DEM height under each footprint.
void load_dem(const SiteInputs& in, Site& site) {
  io::Dem dem = io::load_dem(in.dem, in.budget);
  const auto& g = dem.grid;
  std::string line = fmt::format("dem {}: {} x {} cells of {:.3g} x {:.3g} m, {} nodata", in.dem, g.width, g.height, g.cell_x_m,
                                 g.cell_y_m, dem.nodata_cells);
  if (!dem.reprojected_from.empty())
    line += fmt::format(" (geographic {} warped to EPSG:{})", dem.reprojected_from, dem.reprojected_to_epsg);
  site.log.push_back(line);
  site.inputs.push_back(in.dem);
  stand_on_dem(site.obstacles, dem.heights, in.dem);
  // The DEM's own cells: coverage.tif then overlays the DEM cell for cell.
  if (!in.resolution_m && g.square_cells()) site.grid = SampleGrid{g.west_m, g.south_m, g.cell_x_m, g.width, g.height};
  site.scene.add_height_field(std::move(dem.heights));
  dem.heights = {};
  site.dem = std::move(dem);
  site.terrain = true;
}

std::optional<io::Georeference> resolve_georeference(const SiteInputs& in, const Site& site) {
  if (!in.crs.empty()) {
    Vec3 o = Vec3::Zero();
    for (std::size_t k = 0; k < in.origin.size() && k < 3; ++k) o[static_cast<int>(k)] = in.origin[k];
    return io::Georeference(in.crs, o);
  }
  if (!in.meshes.empty())
    if (auto g = io::read_georeference_sidecar(in.meshes.front())) return g;
  if (site.dem && !site.dem->crs_wkt.empty()) return io::Georeference(site.dem->crs_wkt);
  return std::nullopt;
}

// The paper's Section 2 setting: flat ground z = 0 under the area and the obstacles.
void add_flat_ground_and_prisms(const SiteInputs& in, Site& site) {
  geometry::TriangleMesh built;
  if (site.flat_ground) {
    auto [lo, hi] = site.area.bounds();
    if (!site.obstacles.empty()) {
      const auto [olo, ohi] = geometry::footprint_bounds(site.obstacles);
      lo = lo.cwiseMin(olo), hi = hi.cwiseMax(ohi);
    }
    const Vec2 m = Vec2::Constant(in.ground_margin_m);
    built = geometry::ground_rectangle(lo - m, hi + m, 0.0);
  }
  for (const auto& o : site.obstacles) built.append(geometry::extrude_prism(o));
  if (built.triangles.empty()) return;
  site.mesh_first_face.push_back(static_cast<std::uint32_t>(site.mesh.triangles.size()));
  site.mesh.append(built);
  site.scene.add_mesh(std::move(built));
}

std::string site_label(const SiteInputs& in) {
  std::string t;
  auto add = [&](const std::string& p) {
    if (!t.empty()) t += " + ";
    t += fs::path(p).filename().string();
  };
  if (!in.dem.empty()) add(in.dem);
  for (const auto& m : in.meshes) add(m);
  if (!in.obstacles.empty()) add(in.obstacles);
  return t.empty() ? std::string("plane z = 0") : t;
}

// The area in the local frame; `surface_xy` is where the surface lies (the test of whether the
// positions are lon/lat or local coordinates).
geometry::MultiPolygon area_in_local(const SiteInputs& in, const io::AreaFile& file, Site& site, const Aabb3& surface_xy) {
  std::string note;
  auto area = io::area_in_local_frame(file, in.area, in.area_crs, site.georeference(), surface_xy, &note);
  if (note != "in the input coordinates") site.log.push_back("area " + in.area + ": " + note);
  return area;
}

// Without --area: the flat ground around the obstacles, the DEM's cells, or the surface's bounds.
geometry::MultiPolygon default_area(const SiteInputs& in, const Site& site) {
  if (site.flat_ground) {
    const auto [lo, hi] = geometry::footprint_bounds(site.obstacles);
    const Vec2 m = Vec2::Constant(in.ground_margin_m);
    return geometry::rectangle(lo - m, hi + m);
  }
  if (site.grid) {
    const SampleGrid& g = *site.grid;
    return geometry::rectangle({g.x0, g.y0}, {g.x0 + g.nx * g.cell_m, g.y0 + g.ny * g.cell_m});
  }
  return geometry::rectangle(site.scene.bounds().min.head<2>(), site.scene.bounds().max.head<2>());
}

}  // namespace

Site load_site(const SiteInputs& in) {
  in.validate();
  Site site;
  site.budget = in.budget;
  site.resolution_m = in.resolution_m;
  site.flat_ground = in.meshes.empty() && in.dem.empty();
  std::optional<io::AreaFile> area_file;
  if (!in.area.empty()) area_file = io::read_area_file(in.area);
  site.area_given = area_file.has_value();
  if (!in.obstacles.empty()) {
    site.obstacles = io::read_footprints_geojson(in.obstacles, in.level_height_m);
    site.terrain = true;  // the hillshade outlines the prisms on the heatmap
  }
  const Aabb3 mesh_bounds = load_meshes(in, site);
  if (!in.dem.empty()) load_dem(in, site);
  if (!in.obstacles.empty()) site.inputs.push_back(in.obstacles);
  site.georef = resolve_georeference(in, site);
  if (site.flat_ground) {
    // The plane is built under the area, so the area comes first; the plane lies wherever the
    // area is, so its coordinates are local unless a CRS is named.
    if (area_file) {
      const auto [lo, hi] = area_file->area.bounds();
      Aabb3 plane;
      plane.extend(Vec3(lo.x(), lo.y(), 0.0));
      plane.extend(Vec3(hi.x(), hi.y(), 0.0));
      site.area = area_in_local(in, *area_file, site, plane);
    } else {
      site.area = default_area(in, site);
    }
  }
  add_flat_ground_and_prisms(in, site);
  site.scene.commit(in.budget);
  site.triangles = site.scene.triangle_count();
  if (!site.flat_ground)
    site.area = area_file ? area_in_local(in, *area_file, site, site.scene.bounds()) : default_area(in, site);
  const std::string hint = up_axis_hint(in, mesh_bounds);
  if (!site.flat_ground) check_area_meets_surface(site, hint);
  if (!hint.empty()) site.warnings.push_back(hint + " (coverage of a mesh on its side is meaningless)");
  for (const auto& p : io::check_obstacles_in_area(site.obstacles, site.area)) site.warnings.push_back("obstacle " + p);
  site.label = site_label(in);
  return site;
}

}  // namespace vantage::site
