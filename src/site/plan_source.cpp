#include "vantage/site/plan_source.hpp"

#include "vantage/core/error.hpp"
#include "vantage/io/waypoints_csv.hpp"

namespace vantage::site {

void PlanInputs::validate() const {
  if (waypoints.empty() == plan.empty()) throw_usage_error("give exactly one of --waypoints CSV or --plan FILE");
  if (kml_relative != "auto" && kml_relative != "terrain" && kml_relative != "takeoff")
    throw_usage_error("--kml-relative must be auto, terrain or takeoff");
}

std::vector<Vec3> LoadedPlan::positions() const {
  std::vector<Vec3> p;
  p.reserve(waypoints.size());
  for (const auto& w : waypoints) p.push_back(w.position);
  return p;
}

io::PlanFormat LoadedPlan::format() const {
  return plan && plan->source_format ? *plan->source_format : io::PlanFormat::kLocalCsv;
}

namespace {

LoadedPlan load_csv(const std::string& path) {
  LoadedPlan out;
  out.source = path;
  out.waypoints = io::read_waypoints_csv(path);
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

}  // namespace

LoadedPlan load_plan(const PlanInputs& in, const Site& site) {
  in.validate();
  if (!in.waypoints.empty()) return load_csv(in.waypoints);
  LoadedPlan out;
  out.source = in.plan;
  io::PlanReadOptions ro;
  ro.kml_relative = in.kml_relative == "terrain"   ? io::KmlRelativeMode::kAboveTerrain
                    : in.kml_relative == "takeoff" ? io::KmlRelativeMode::kRelativeToTakeoff
                                                   : io::KmlRelativeMode::kAuto;
  out.plan = io::read_flight_plan(in.plan, ro);
  out.waypoints = io::resolve_plan(*out.plan, site.georeference(), site.surface_query(), &out.report);
  if (out.waypoints.empty()) throw_input_error(in.plan, 0, "plan has no waypoint with a position");
  return out;
}

std::optional<io::PlanFormat> out_plan_format(const std::string& path, const std::string& name, const Site& site) {
  if (path.empty()) return std::nullopt;
  const std::optional<io::PlanFormat> f = name.empty() ? io::plan_format_from_extension(path) : io::plan_format_from_name(name);
  if (!f)
    throw_usage_error("--out-plan " + path +
                      ": cannot tell the plan format (.plan, .waypoints, .kml, .kmz, .csv); give --plan-format "
                      "qgc|wpl|kml|kmz|litchi|wpml|csv");
  if (!site.georef && !io::plan_format_supports(*f, io::PositionKind::kLocal, io::AltitudeFrame::kLocal))
    throw_usage_error("--out-plan: " + std::string(io::plan_format_name(*f)) +
                      " stores lat/lon, but the input has no georeference (--crs/--origin or a <mesh>.georef.json sidecar); "
                      "use .csv");
  return f;
}

void write_plan(const std::string& path, io::PlanFormat format, const std::vector<Waypoint>& waypoints,
                const LoadedPlan* source, const Site& site) {
  const io::FlightPlan* tmpl = source && source->plan ? &*source->plan : nullptr;
  if (format == io::PlanFormat::kLocalCsv && !tmpl) {
    io::write_waypoints_csv(path, waypoints);
    return;
  }
  const io::FlightPlan plan = io::plan_from_waypoints(waypoints, tmpl, site.georeference(), site.surface_query(), std::nullopt);
  io::write_flight_plan(path, plan, format);
}

std::vector<Waypoint> waypoints_at(const std::vector<Vec3>& positions) {
  std::vector<Waypoint> w(positions.size());
  for (std::size_t k = 0; k < positions.size(); ++k) w[k].position = positions[k];
  return w;
}

}  // namespace vantage::site
