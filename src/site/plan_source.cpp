#include "vantage/site/plan_source.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <optional>
#include <stdexcept>

#include "vantage/core/error.hpp"
#include "vantage/io/atomic_file.hpp"
#include "vantage/io/photo_plan.hpp"
#include "vantage/io/plan_resolve.hpp"
#include "vantage/io/waypoints_csv.hpp"

namespace vantage::site {

namespace {

constexpr const char* kHomeUsage = "`home` must be LAT,LON[,ALT], first-waypoint or surface";

// --home LAT,LON[,ALT] as numbers; nullopt for the keywords and for "".
std::optional<io::HomePosition> parse_home(const std::string& text) {
  if (text.empty() || text == "first-waypoint" || text == "surface") return std::nullopt;
  std::vector<double> v;
  std::size_t start = 0;
  while (start <= text.size()) {
    const std::size_t comma = std::min(text.find(',', start), text.size());
    const std::string part = text.substr(start, comma - start);
    std::size_t used = 0;
    double x = NAN;
    try {
      x = std::stod(part, &used);
    } catch (const std::exception&) {
      throw_usage_error(kHomeUsage);
    }
    if (used != part.size() || !std::isfinite(x)) throw_usage_error(kHomeUsage);
    v.push_back(x);
    start = comma + 1;
  }
  if (v.size() < 2 || v.size() > 3) throw_usage_error(kHomeUsage);
  if (std::fabs(v[0]) > 90 || std::fabs(v[1]) > 180) throw_usage_error("`home`: latitude/longitude out of range");
  return io::HomePosition{v[0], v[1], v.size() == 3 ? std::optional<double>(v[2]) : std::nullopt};
}

// The plan's home as --home says.
void apply_home(io::FlightPlan& plan, const std::string& home) {
  if (home.empty()) return;
  if (const auto h = parse_home(home)) {
    plan.home = *h;
    plan.notes.push_back("home from --home " + home);
  } else if (home == "surface") {
    if (!plan.home)
      throw_input_error(plan.source_path, 0,
                        "`home` surface: the plan has no home position; give `home` LAT,LON[,ALT] or `home` first-waypoint");
    plan.home->alt_amsl_m.reset();
    plan.notes.push_back("--home surface: home on the surface under the plan's home position");
  } else {
    for (const auto& item : plan.items)
      if (item.position == io::PositionKind::kGeographic) {
        plan.home = io::HomePosition{item.lat_deg, item.lon_deg, std::nullopt};
        plan.notes.push_back("--home first-waypoint: takeoff on the surface under the first waypoint (" + item.source_location +
                             ")");
        return;
      }
    throw_input_error(plan.source_path, 0, "`home` first-waypoint: the plan has no waypoint in lat/lon");
  }
}

}  // namespace

void PlanInputs::validate() const {
  if (waypoints.empty() == plan.empty()) throw_usage_error("give exactly one of `waypoints` CSV or `plan` FILE");
  if (kml_relative != "auto" && kml_relative != "terrain" && kml_relative != "takeoff")
    throw_usage_error("`kml_relative` must be auto, terrain or takeoff");
  parse_home(home);
  if (altitude_default_m && !(std::isfinite(*altitude_default_m) && *altitude_default_m > -500 && *altitude_default_m < 10000))
    throw_usage_error("`altitude_default` must be a height in metres");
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

void LoadedPlan::release_plan_items() {
  if (plan) std::vector<io::PlanItem>().swap(plan->items);
}

namespace {

LoadedPlan load_csv(const std::string& path) {
  LoadedPlan out;
  out.source = path;
  out.waypoints = io::read_waypoints_csv(path);
  out.report.waypoints.reserve(out.waypoints.size());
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
  ro.altitude_default_m = in.altitude_default_m;
  ro.budget = site.budget;
  out.plan = io::read_flight_plan(in.plan, ro);
  apply_home(*out.plan, in.home);
  out.waypoints = io::resolve_plan(*out.plan, site.georeference(), site.surface_query(), &out.report);
  if (out.waypoints.empty()) throw_input_error(in.plan, 0, "plan has no waypoint with a position");
  return out;
}

std::optional<io::PlanFormat> input_plan_format(const PlanInputs& inputs) {
  if (!inputs.waypoints.empty()) return io::PlanFormat::kLocalCsv;
  if (!inputs.plan.empty()) return io::detect_plan_format(inputs.plan);
  return std::nullopt;
}

std::optional<io::PlanFormat> out_plan_format(const std::string& path, const std::string& name, const Site& site,
                                              std::optional<io::PlanFormat> input_format) {
  if (path.empty()) return std::nullopt;
  const std::optional<io::PlanFormat> f = name.empty()
                                              ? std::optional<io::PlanFormat>(io::plan_format_for_output(path, input_format))
                                              : io::plan_format_from_name(name);
  if (!f) throw_usage_error("`plan_format` must be qgc, wpl, kml, kmz, litchi, wpml or csv");
  // The plan is staged and moved into place at the end: a place it can never go fails now.
  io::check_writable_file_path(path, "`out_plan`");
  if (!site.georef && !io::plan_format_supports(*f, io::PositionKind::kLocal, io::AltitudeFrame::kLocal))
    throw_usage_error("`out_plan`: " + std::string(io::plan_format_name(*f)) +
                      " stores lat/lon, but the input has no georeference (`crs`/`origin` or a <mesh>.georef.json sidecar); "
                      "use .csv");
  return f;
}

void write_plan(const std::string& path, io::PlanFormat format, const std::vector<Waypoint>& waypoints, const LoadedPlan* source,
                const Site& site) {
  const io::FlightPlan* tmpl = source && source->plan ? &*source->plan : nullptr;
  if (format == io::PlanFormat::kLocalCsv && !tmpl) {
    io::write_waypoints_csv(path, waypoints);
    return;
  }
  const io::FlightPlan plan = io::plan_from_waypoints(waypoints, tmpl, site.georeference(), site.surface_query(), std::nullopt);
  io::write_flight_plan(path, plan, format);
}

namespace {

// `write` into `out`'s staging file for `final_path`; its errors name `final_path`, never the staging file.
void write_staged(io::StagedDirectory& out, const std::string& final_path, const std::function<void(const std::string&)>& write) {
  const std::string staged = out.path_for(final_path);
  try {
    write(staged);
  } catch (const Error& e) {
    std::string message = e.what();
    for (std::size_t at = message.find(staged); at != std::string::npos; at = message.find(staged, at + final_path.size()))
      message.replace(at, staged.size(), final_path);
    throw Error(e.category(), message, e.file() == staged ? final_path : e.file(), e.line());
  }
}

}  // namespace

void write_plan_staged(io::StagedDirectory& out, const std::string& final_path, io::PlanFormat format,
                       const std::vector<Waypoint>& waypoints, const LoadedPlan* source, const Site& site) {
  write_staged(out, final_path, [&](const std::string& path) { write_plan(path, format, waypoints, source, site); });
}

void write_refly_plan_staged(io::StagedDirectory& out, const std::string& final_path, io::PlanFormat format,
                             const std::vector<Waypoint>& waypoints, const LoadedPlan& source, const Site& site) {
  write_staged(out, final_path, [&](const std::string& path) {
    if (format == io::PlanFormat::kLocalCsv) return io::write_waypoints_csv(path, waypoints);
    // The source's home, speed and altitude frame, none of its items: its surveys and
    // triggers would fire again over what the flight did photograph.
    io::FlightPlan tmpl;
    std::optional<io::AltitudeFrame> frame;
    if (source.plan) {
      tmpl.home = source.plan->home;
      tmpl.speed_mps = source.plan->speed_mps;
      tmpl.home_current = source.plan->home_current;
      tmpl.source_format = source.plan->source_format;
      tmpl.source_path = source.plan->source_path;
      for (const io::PlanItem& item : source.plan->items)
        if (item.has_position()) {
          if (item.frame != io::AltitudeFrame::kClampToGround) frame = item.frame;
          break;
        }
    }
    io::FlightPlan plan = io::plan_from_waypoints(waypoints, &tmpl, site.georeference(), site.surface_query(), frame);
    io::add_photo_at_each_waypoint(plan, format, true);
    io::write_flight_plan(path, plan, format);
  });
}

std::vector<Waypoint> waypoints_at(const std::vector<Vec3>& positions) {
  std::vector<Waypoint> w(positions.size());
  for (std::size_t k = 0; k < positions.size(); ++k) w[k].position = positions[k];
  return w;
}

}  // namespace vantage::site
