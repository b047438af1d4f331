#include "plan_inputs.hpp"

#include "vantage/core/error.hpp"
#include "vantage/io/waypoints_csv.hpp"

namespace vantage::cli {

void add_georef_options(CLI::App* app, PlanInputs& in) {
  app->add_option("--crs", in.crs, "CRS of the mesh coordinates (EPSG:xxxx, WKT or PROJ string); default: the mesh's .georef.json sidecar or the DEM's CRS");
  app->add_option("--origin", in.origin, "Where the mesh's (0,0,0) lies in --crs: E,N[,U] (default 0,0,0)")->delimiter(',')->expected(2, 3);
}

void add_plan_options(CLI::App* app, PlanInputs& in) {
  app->add_option("--waypoints", in.waypoints, "Waypoints CSV x,y,z[,yaw] in the input's coordinates");
  app->add_option("--plan", in.plan,
                  "Flight plan: QGroundControl .plan, MAVLink WPL (.waypoints/.txt), KML/KMZ, Litchi CSV, DJI WPML .kmz");
  app->add_option("--kml-relative", in.kml_relative, "How KML relativeToGround is read: auto, terrain or takeoff")
      ->check(CLI::IsMember({"auto", "terrain", "takeoff"}));
  add_georef_options(app, in);
}

std::optional<io::Georeference> resolve_georeference(const PlanInputs& in, const SceneInputs& scene, const SceneLoad& loaded) {
  if (!in.origin.empty() && in.crs.empty()) throw_usage_error("--origin needs --crs");
  if (!in.crs.empty()) {
    Vec3 o = Vec3::Zero();
    for (std::size_t k = 0; k < in.origin.size() && k < 3; ++k) o[static_cast<int>(k)] = in.origin[k];
    return io::Georeference(in.crs, o);
  }
  if (!scene.meshes.empty())
    if (auto g = io::read_georeference_sidecar(scene.meshes.front())) return g;
  if (loaded.dem && !loaded.dem->crs_wkt.empty()) return io::Georeference(loaded.dem->crs_wkt);
  return std::nullopt;
}

io::SurfaceQuery surface_query(const scene::Scene& scene) {
  return [&scene](double x, double y) -> std::optional<double> {
    const auto hit = scene.top_surface(x, y);
    if (!hit) return std::nullopt;
    return hit->position.z();
  };
}

LoadedPlan load_plan(const PlanInputs& in, const io::Georeference* georef, const scene::Scene& scene) {
  if (in.waypoints.empty() == in.plan.empty()) throw_usage_error("give exactly one of --waypoints CSV or --plan FILE");
  LoadedPlan out;
  if (!in.waypoints.empty()) {
    out.source = in.waypoints;
    out.waypoints = io::read_waypoints_csv(in.waypoints);
    for (std::size_t k = 0; k < out.waypoints.size(); ++k) {
      io::ResolvedAltitude r;
      r.item_index = k;
      r.frame = io::AltitudeFrame::kLocal;
      r.reference = AltitudeReference::kLocal;
      r.plan_altitude_m = out.waypoints[k].position.z();
      r.description = "local z from the CSV";
      out.report.waypoints.push_back(r);
    }
    return out;
  }
  out.source = in.plan;
  io::PlanReadOptions ro;
  ro.kml_relative = in.kml_relative == "terrain"   ? io::KmlRelativeMode::kAboveTerrain
                    : in.kml_relative == "takeoff" ? io::KmlRelativeMode::kRelativeToTakeoff
                                                   : io::KmlRelativeMode::kAuto;
  out.plan = io::read_flight_plan(in.plan, ro);
  out.waypoints = io::resolve_plan(*out.plan, georef, surface_query(scene), &out.report);
  if (out.waypoints.empty()) throw_input_error(in.plan, 0, "plan has no waypoint with a position");
  return out;
}

void write_plan(const std::string& path, const std::vector<Waypoint>& waypoints, const LoadedPlan& loaded,
                const io::Georeference* georef, const scene::Scene& scene) {
  const auto format = io::plan_format_from_extension(path);
  if (!format) throw_usage_error("--out-plan " + path + ": unknown plan format extension (.plan, .waypoints, .kml, .kmz, .csv)");
  if (*format == io::PlanFormat::kLocalCsv && !loaded.plan) {
    io::write_waypoints_csv(path, waypoints);
    return;
  }
  const io::FlightPlan* tmpl = loaded.plan ? &*loaded.plan : nullptr;
  const io::FlightPlan plan = io::plan_from_waypoints(waypoints, tmpl, georef, surface_query(scene), std::nullopt);
  io::write_flight_plan(path, plan, *format);
}

}  // namespace vantage::cli
