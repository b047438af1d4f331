// `vantage mesh extrude FOOTPRINTS.geojson [--area A] --out F.obj`: building footprints with a
// height or levels property become prisms on a flat ground at z = 0, so that OpenStreetMap-style
// data becomes a scene; with --dem the prisms stand on the terrain instead.
#include <CLI/CLI.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <system_error>
#include <tuple>

#include "commands.hpp"
#include "vantage/core/error.hpp"
#include "vantage/geometry/extrude.hpp"
#include "vantage/io/area_geojson.hpp"
#include "vantage/io/dem.hpp"
#include "vantage/io/obj_writer.hpp"
#include "vantage/io/obstacles.hpp"

namespace vantage::cli {
namespace {

struct ExtrudeOptions {
  std::string footprints;
  std::string area;
  std::string dem;
  std::string out;
  double margin_m = 10.0;
  double level_height_m = io::kDefaultLevelHeight_m;
  bool force = false;
};

void run_extrude(const ExtrudeOptions& o) {
  if (std::filesystem::path(o.out).extension() != ".obj") throw_usage_error("--out: only Wavefront .obj is written (got '" + o.out + "')");
  std::error_code ec;
  if (!o.force && std::filesystem::exists(o.out, ec))
    throw_usage_error("--out '" + o.out + "' exists; pass --force to overwrite it");
  if (!(o.margin_m >= 0.0) || !std::isfinite(o.margin_m)) throw_usage_error("--margin must be 0 or positive metres");
  auto prisms = io::read_footprints_geojson(o.footprints, o.level_height_m);
  auto [lo, hi] = geometry::footprint_bounds(prisms);
  std::size_t outside = 0;
  if (!o.area.empty()) {
    const auto area = io::read_area_geojson(o.area);
    std::tie(lo, hi) = area.bounds();
    for (const auto& p : prisms) outside += io::containing_polygon(p, area) < 0 ? 1 : 0;
  }
  const Vec2 m = Vec2::Constant(o.margin_m);
  geometry::TriangleMesh mesh;
  std::string ground = "a ground plane z = 0";
  if (!o.dem.empty()) {
    // On terrain: the DEM is the ground, and each prism stands on the lowest DEM height under it
    // (its walls then reach the ground on every side; the roof is base + height).
    const io::Dem dem = io::load_dem(o.dem);
    for (auto& p : prisms) {
      const double base = geometry::lowest_ground_under(dem.heights, p.footprint);
      if (std::isnan(base)) throw Error(ErrorCategory::kInput, p.source + " lies outside the DEM " + o.dem);
      p.base_z_m = base;
    }
    mesh = geometry::height_field_mesh(dem.heights);
    for (const auto& p : prisms) mesh.append(geometry::extrude_prism(p));
    ground = "the DEM " + o.dem;
  } else {
    mesh = geometry::extrude_scene(prisms, lo - m, hi + m, 0.0);
  }
  double top = 0.0;
  for (const auto& p : prisms) top = std::max(top, p.top_z_m());
  io::write_obj(o.out, mesh,
                "vantage mesh extrude " + o.footprints + (o.area.empty() ? "" : " --area " + o.area) + "\n" +
                    std::to_string(prisms.size()) + " prisms on " + ground + "; local metres, z up");
  if (o.dem.empty())
    std::printf("extrude: %zu prisms (tallest %.2f m), ground x [%.2f, %.2f] y [%.2f, %.2f], %zu triangles\n", prisms.size(),
                top, lo.x() - o.margin_m, hi.x() + o.margin_m, lo.y() - o.margin_m, hi.y() + o.margin_m,
                mesh.triangle_count());
  else
    std::printf("extrude: %zu prisms on the DEM (highest roof z %.2f m), %zu triangles\n", prisms.size(), top,
                mesh.triangle_count());
  if (outside > 0) std::fprintf(stderr, "vantage: warning: %zu footprint(s) lie outside --area\n", outside);
  std::printf("wrote %s\n", o.out.c_str());
}

}  // namespace

void setup_mesh_extrude(CLI::App& mesh) {
  auto o = std::make_shared<ExtrudeOptions>();
  auto* sub = mesh.add_subcommand("extrude", "Prisms from GeoJSON footprints (height or levels property) on a ground plane z = 0 or a DEM");
  sub->add_option("footprints", o->footprints, "GeoJSON FeatureCollection of Polygon/MultiPolygon footprints")->required();
  sub->add_option("--area", o->area, "Ground over this area's bounds (default: the footprints' bounds)");
  sub->add_option("--dem", o->dem, "Stand the prisms on this DEM (GDAL raster) and use it as the ground");
  sub->add_option("--margin", o->margin_m, "Ground extends this far beyond the area or bounds, metres (default 10)");
  sub->add_option("--level-height", o->level_height_m, "Metres per level for `levels` (default 3)");
  sub->add_option("--out", o->out, "Output .obj file (written atomically)")->required();
  sub->add_flag("--force", o->force, "Overwrite --out when it exists");
  sub->callback([o] { run_extrude(*o); });
}

}  // namespace vantage::cli
