// `vantage mesh extrude FOOTPRINTS.geojson [--area A] --out F.obj`: building footprints with a
// height or levels property become prisms on a flat ground at z = 0, so that OpenStreetMap-style
// data becomes a scene; with --dem the prisms stand on the terrain instead.
#include <fmt/core.h>

#include <memory>
#include <string>

#include "commands.hpp"
#include "options.hpp"
#include "vantage/io/obj_writer.hpp"
#include "vantage/site/footprint_scene.hpp"

namespace vantage::cli {
namespace {

struct ExtrudeOptions {
  site::FootprintSceneInputs scene;
  MeshOutput output;
};

void run_extrude(const ExtrudeOptions& o) {
  o.output.check();
  const site::FootprintScene s = site::build_footprint_scene(o.scene);
  io::write_obj(o.output.out, s.mesh,
                "vantage mesh extrude " + o.scene.footprints + (o.scene.area.empty() ? "" : " --area " + o.scene.area) + "\n" +
                    std::to_string(s.prisms.size()) + " prisms on " + s.ground + "; local metres, z up");
  if (o.scene.dem.empty())
    fmt::print("extrude: {} prisms (tallest {:.2f} m), ground x [{:.2f}, {:.2f}] y [{:.2f}, {:.2f}], {} triangles\n",
               s.prisms.size(), s.top_z_m, s.ground_min.x(), s.ground_max.x(), s.ground_min.y(), s.ground_max.y(),
               s.mesh.triangle_count());
  else
    fmt::print("extrude: {} prisms on the DEM (highest roof z {:.2f} m), {} triangles\n", s.prisms.size(), s.top_z_m,
               s.mesh.triangle_count());
  if (s.outside_area > 0) warn(fmt::format("{} footprint(s) lie outside --area", s.outside_area));
  fmt::print("wrote {}\n", o.output.out);
}

}  // namespace

void setup_mesh_extrude(CLI::App& mesh) {
  auto o = std::make_shared<ExtrudeOptions>();
  auto* sub = mesh.add_subcommand("extrude",
                                  "Prisms from GeoJSON footprints (height or levels property) on a ground plane z = 0 or a DEM");
  sub->add_option("footprints", o->scene.footprints, "GeoJSON FeatureCollection of Polygon/MultiPolygon footprints")->required();
  sub->add_option("--area", o->scene.area, "Ground over this area's bounds (default: the footprints' bounds)");
  sub->add_option("--dem", o->scene.dem, "Stand the prisms on this DEM (GDAL raster) and use it as the ground");
  sub->add_option("--margin", o->scene.margin_m, "Ground extends this far beyond the area or bounds, metres (default 10)");
  sub->add_option("--level-height", o->scene.level_height_m, "Metres per level for `levels` (default 3)");
  add_mesh_output_options(sub, o->output);
  sub->callback([o] { run_extrude(*o); });
}

}  // namespace vantage::cli
