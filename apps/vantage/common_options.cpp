#include "common_options.hpp"

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <algorithm>
#include <cstdio>

#include "vantage/core/error.hpp"
#include "vantage/io/area_geojson.hpp"
#include "vantage/io/mesh.hpp"

namespace vantage::cli {

void add_scene_options(CLI::App* app, SceneInputs& in) {
  app->add_option("--mesh", in.meshes, "Mesh file(s) assimp reads (OBJ, PLY, STL, glTF/GLB, DAE, 3DS, FBX …); repeatable");
  app->add_option("--dem", in.dem, "DEM raster GDAL reads (GeoTIFF, ASCII grid, DTED, .hgt …); with --mesh: buildings on terrain");
  app->add_option("--up", in.up, "Up axis of the mesh files: z (default) or y (glTF)")
      ->check(CLI::IsMember({"z", "y"}));
  app->add_option("--scale", in.scale, "Scale factor applied to mesh coordinates (default 1)");
}

void add_camera_options(CLI::App* app, CameraInputs& in) {
  app->add_option("--camera-fov", in.fov_deg, "Full cone angle α of the downward camera, degrees (default 90)");
  app->add_option("--max-range", in.max_range_m, "Ignore samples farther than this slant range, metres (default: no limit)");
  app->add_option("--max-gsd", in.max_gsd_cm, "Ignore samples seen coarser than this GSD, cm (default: no limit)");
  app->add_option("--max-incidence", in.max_incidence_deg,
                  "Ignore samples seen at more than this angle from their normal, degrees (default 90 = off)");
  app->add_option("--pixel-pitch", in.pixel_pitch_um, "Sensor pixel pitch, µm, for GSD (default 2.41)");
  app->add_option("--focal", in.focal_mm, "Lens focal length, mm, for GSD (default 8.8)");
}

void add_target_options(CLI::App* app, TargetInputs& in) {
  app->add_option("--area", in.area,
                  "Area of interest: GeoJSON Polygon/MultiPolygon with holes, in the input's coordinates, or WGS84 lon/lat "
                  "(RFC 7946), or the CRS of its crs member (default: the surface's XY bounds)");
  app->add_option("--area-crs", in.area_crs, "CRS of the --area coordinates (EPSG:xxxx, WKT, PROJ; \"local\" = the input's)");
  app->add_option("--resolution", in.resolution_m, "Target sample spacing, metres (default: about 250k cells over the area)");
}

SceneLoad load_scene(const SceneInputs& in, bool verbose) {
  if (in.meshes.empty() && in.dem.empty()) throw_usage_error("give the surface: --mesh FILE and/or --dem FILE");
  io::MeshLoadOptions mo;
  mo.up = in.up == "y" ? io::UpAxis::kY : io::UpAxis::kZ;
  mo.scale = in.scale;
  SceneLoad out;
  for (const auto& path : in.meshes) {
    auto r = io::load_mesh(path, mo);
    const Aabb3 b = r.mesh.bounds();
    if (verbose) {
      std::printf("mesh %s: %zu triangles", path.c_str(), r.mesh.triangle_count());
      if (r.degenerate_dropped) std::printf(" (%zu degenerate dropped)", r.degenerate_dropped);
      std::printf(", bounds x %.2f..%.2f y %.2f..%.2f z %.2f..%.2f\n", b.min.x(), b.max.x(), b.min.y(), b.max.y(), b.min.z(),
                  b.max.z());
    }
    out.degenerate_dropped += r.degenerate_dropped;
    out.inputs.push_back(path);
    out.scene.add_mesh(std::move(r.mesh));
  }
  if (!in.dem.empty()) {
    io::Dem dem = io::load_dem(in.dem);
    if (verbose) {
      const auto& h = dem.heights;
      std::printf("dem %s: %d x %d cells of %.3g x %.3g m, %zu nodata", in.dem.c_str(), h.nx, h.ny, h.dx, h.dy,
                  dem.nodata_cells);
      if (!dem.reprojected_from.empty())
        std::printf(" (geographic %s warped to EPSG:%d)", dem.reprojected_from.c_str(), dem.reprojected_to_epsg);
      std::printf("\n");
    }
    out.inputs.push_back(in.dem);
    out.crs_wkt = dem.crs_wkt;
    out.scene.add_height_field(std::move(dem.heights));
    dem.heights = {};
    out.dem = std::move(dem);
  }
  out.scene.commit();
  out.triangles = out.scene.triangle_count();
  return out;
}

std::string inputs_title(const SceneInputs& in) {
  std::string t;
  auto add = [&](const std::string& p) {
    if (!t.empty()) t += " + ";
    t += std::filesystem::path(p).filename().string();
  };
  if (!in.dem.empty()) add(in.dem);
  for (const auto& m : in.meshes) add(m);
  return t;
}

coverage::VisibilityOptions visibility_options(const CameraInputs& in) {
  coverage::VisibilityOptions o;
  o.cone.fov_deg = in.fov_deg;
  if (in.max_range_m && !(*in.max_range_m > 0 && std::isfinite(*in.max_range_m)))
    throw_usage_error("--max-range must be a positive number of metres");
  if (in.max_gsd_cm && !(*in.max_gsd_cm > 0 && std::isfinite(*in.max_gsd_cm)))
    throw_usage_error("--max-gsd must be a positive number of centimetres");
  o.max_range_m = in.max_range_m.value_or(INFINITY);
  o.max_gsd_cm = in.max_gsd_cm.value_or(INFINITY);
  o.max_incidence_deg = in.max_incidence_deg;
  o.optics.pixel_pitch_um = in.pixel_pitch_um;
  o.optics.focal_mm = in.focal_mm;
  o.validate();
  return o;
}

coverage::SamplingOptions sampling_options(const TargetInputs& in, const SceneLoad& scene, const io::Georeference* georef,
                                           bool verbose) {
  coverage::SamplingOptions s;
  if (in.resolution_m) {
    if (!(*in.resolution_m > 0 && std::isfinite(*in.resolution_m)))
      throw_usage_error("--resolution must be a positive number of metres");
    s.resolution_m = *in.resolution_m;
  }
  if (!in.area.empty()) {
    std::string note;
    s.area = io::area_in_local_frame(io::read_area_file(in.area), in.area, in.area_crs, georef, scene.scene.bounds(), &note);
    if (verbose && note != "in the input coordinates") std::printf("area %s: %s\n", in.area.c_str(), note.c_str());
  } else if (!in.area_crs.empty()) {
    throw_usage_error("--area-crs needs --area");
  }
  if (scene.dem && !in.resolution_m) {
    // The DEM's own cells: coverage.tif then overlays the DEM cell for cell.
    const auto& gt = scene.dem->geotransform;
    if (std::abs(gt[1] + gt[5]) <= 1e-9 * gt[1]) {
      coverage::RasterFrame f;
      f.resolution_m = gt[1];
      f.x0 = gt[0];
      f.y0 = gt[3] + scene.dem->height * gt[5];
      f.nx = scene.dem->width;
      f.ny = scene.dem->height;
      s.frame = f;
      if (!s.area) s.area = geometry::rectangle({f.x0, f.y0}, {f.x0 + f.nx * f.resolution_m, f.y0 + f.ny * f.resolution_m});
    }
  }
  return s;
}

bool stderr_is_terminal() { return ::isatty(STDERR_FILENO) == 1; }

std::string percent_text(double fraction) {
  char buf[32];
  const double p = 100.0 * fraction;
  if (fraction < 1.0 && p >= 99.95)
    std::snprintf(buf, sizeof buf, "%.2f %%", std::min(p, 99.99));
  else
    std::snprintf(buf, sizeof buf, "%.1f %%", p);
  return buf;
}

}  // namespace vantage::cli
