#include "sight_options.hpp"

#include <fmt/core.h>

#include <array>
#include <cmath>
#include <sstream>

#include "options.hpp"
#include "vantage/core/error.hpp"
#include "vantage/coverage/rth_home.hpp"

namespace vantage::cli {

namespace {

constexpr double kEyeHeight_m = 1.8;  // a standing adult's eye; the remote pilot holds the transmitter there

// "A,B[,H]" as numbers: H defaults to the eye height. A usage error naming `option` otherwise.
std::array<double, 3> parse_position(const std::string& text, const std::string& option, const char* form) {
  std::vector<double> v;
  std::stringstream in(text);
  std::string part;
  while (std::getline(in, part, ',')) {
    double x = NAN;
    try {
      std::size_t used = 0;
      x = std::stod(part, &used);
      if (used != part.size()) x = NAN;
    } catch (const std::exception&) {
    }
    if (!std::isfinite(x)) throw_usage_error(fmt::format("{} {}: \"{}\" is not a number; give {}", option, text, part, form));
    v.push_back(x);
  }
  if (v.size() != 2 && v.size() != 3) throw_usage_error(fmt::format("{} {}: give {}", option, text, form));
  return {v[0], v[1], v.size() == 3 ? v[2] : kEyeHeight_m};
}

constexpr const char* kXyForm = "X,Y[,H] (site coordinates, H metres above the surface, default 1.8)";
constexpr const char* kLonLatForm = "LON,LAT[,H] (degrees WGS84, H metres above the surface, default 1.8)";

// The observers of one option: site coordinates, or lon/lat through the site's georeference.
void place(std::vector<coverage::Observer>& out, const std::vector<std::string>& texts, bool lonlat, const std::string& option,
           const std::string& label, const site::Site& site) {
  for (const auto& text : texts) {
    const auto p = parse_position(text, option, lonlat ? kLonLatForm : kXyForm);
    double x = p[0], y = p[1];
    if (lonlat) {
      if (std::abs(p[0]) > 180 || std::abs(p[1]) > 90)
        throw_usage_error(option + " " + text + ": longitude/latitude out of range");
      const io::Georeference* g = site.georeference();
      if (!g)
        throw_usage_error(
            option + " needs a georeference (--crs/--origin or a <mesh>.georef.json sidecar); give the site coordinates instead");
      const Vec3 local = g->local_from_wgs84(p[1], p[0], 0.0);
      x = local.x(), y = local.y();
    }
    const std::string name = texts.size() + out.size() > 1 ? fmt::format("{} {}", label, out.size() + 1) : label;
    out.push_back(coverage::observer_at(site.scene, x, y, p[2], name, option + " " + text));
  }
}

}  // namespace

void SightOptions::validate() const {
  for (const auto& t : pilots) parse_position(t, "--pilot", kXyForm);
  for (const auto& t : gcs) parse_position(t, "--gcs", kXyForm);
  for (const auto& t : pilots_lonlat) parse_position(t, "--pilot-lonlat", kLonLatForm);
  for (const auto& t : gcs_lonlat) parse_position(t, "--gcs-lonlat", kLonLatForm);
  los.validate();
  coverage::parse_rth_behaviour(rth);
  if (rth_altitude_m && !(*rth_altitude_m > 0.0 && std::isfinite(*rth_altitude_m)))
    throw_usage_error("--rth-altitude must be a positive number of metres above home");
}

void add_sight_options(CLI::App* app, SightOptions& o) {
  app->add_option("--pilot", o.pilots,
                  "Remote pilot (or visual observer) at X,Y[,H]: site coordinates, eye H m above the surface (default 1.8); "
                  "repeatable. Checks the visual line of sight along every leg");
  app->add_option("--pilot-lonlat", o.pilots_lonlat, "A pilot at LON,LAT[,H] (WGS84 degrees; needs a georeference); repeatable");
  app->add_option("--gcs", o.gcs,
                  "Radio antenna (ground control station) at X,Y[,H], H m above the surface (default 1.8); repeatable. "
                  "Default: the pilots' transmitters");
  app->add_option("--gcs-lonlat", o.gcs_lonlat, "A radio antenna at LON,LAT[,H] (WGS84 degrees); repeatable");
  app->add_option("--los-step", o.los.step_m,
                  "Line of sight and return to home checked from points at most this far apart along the legs, metres "
                  "(default 1)");
  o.vlos_option = app->add_option("--vlos-max-distance", o.los.vlos_max_distance_m,
                                  "Visual line-of-sight range: horizontal distance to the nearest pilot, metres (default 500, "
                                  "UK CAA CAP 722 3.11)");
  app->add_option("--radio-frequency", o.los.radio_frequency_ghz,
                  "Radio link frequency for the first Fresnel zone, GHz (default 2.4); 60 % of the zone must be clear");
  app->add_option("--rth-altitude", o.rth_altitude_m,
                  "Return-to-home altitude above home, metres (ArduPilot RTL_ALT, PX4 RTL_RETURN_ALT): checks the way home "
                  "from every point of the route (home: the plan's, --home, else the ground under the first waypoint)");
  app->add_option("--rth", o.rth, "Return-to-home behaviour: climb-then-return (the ArduPilot and PX4 default)");
}

namespace {

// Observers and home placed on the site: every input checked before any work (an observer or a
// home off the surface fails first).
struct PlacedSight {
  std::vector<coverage::Observer> pilots, radios;
  std::optional<coverage::RthHome> home;
};

PlacedSight place_sight(const SightOptions& o, const site::Site& site, const site::LoadedPlan& plan,
                        const std::string& home_option) {
  PlacedSight p;
  place(p.pilots, o.pilots, false, "--pilot", "pilot", site);
  place(p.pilots, o.pilots_lonlat, true, "--pilot-lonlat", "pilot", site);
  place(p.radios, o.gcs, false, "--gcs", "gcs", site);
  place(p.radios, o.gcs_lonlat, true, "--gcs-lonlat", "gcs", site);
  if (o.rth_altitude_m) p.home = coverage::rth_home(site, plan, home_option);
  return p;
}

coverage::LineOfSightSettings los_settings(const SightOptions& o, std::vector<coverage::Observer>& radios,
                                           const std::vector<coverage::Observer>& pilots) {
  coverage::LineOfSightSettings s = o.los;
  if (o.vlos_option && o.vlos_option->count() > 0) s.vlos_source = "--vlos-max-distance";
  s.radio_source = radios.empty() ? "the pilots' transmitters (no --gcs given)" : "--gcs";
  if (radios.empty()) radios = pilots;
  return s;
}

coverage::RthSettings rth_settings(const SightOptions& o, double clearance_m) {
  coverage::RthSettings s;
  s.altitude_m = *o.rth_altitude_m;
  s.behaviour = coverage::parse_rth_behaviour(o.rth);
  s.clearance_m = clearance_m;
  s.step_m = o.los.step_m;
  return s;
}

void print_los(const coverage::LineOfSight& l, std::size_t pilots, const std::string& file, bool quiet) {
  const auto& s = l.settings;
  if (!quiet) {
    if (pilots > 0)
      fmt::print(
          "line of sight: {} observer{}, lost on {} of {} legs ({:.1f} m of {:.0f} m, {:.1f} % in sight, {:.0f} % "
          "certified clear between the {:g} m samples); farthest {:.0f} m (limit {:.0f} m)\n",
          pilots, pilots == 1 ? "" : "s", l.legs_with_loss, l.legs.size(), l.lost_length_m, l.length_m,
          l.length_m > 0 ? 100.0 * (1.0 - l.lost_length_m / l.length_m) : 100.0, 100.0 * l.certified_share, s.step_m,
          l.max_distance_m, s.vlos_max_distance_m);
    fmt::print("radio: {:g} GHz from {}: first Fresnel zone {:.0f} % clear on {:.1f} % of the route\n", s.radio_frequency_ghz,
               s.radio_source, 100.0 * s.fresnel_clear_share, 100.0 * l.fresnel_share);
  }
  if (l.legs_with_loss > 0)
    warn(fmt::format("line of sight to the pilot lost on {} leg(s), {:.1f} m; see \"line_of_sight\" in {}", l.legs_with_loss,
                     l.lost_length_m, file));
  if (l.legs_beyond_vlos > 0)
    warn(fmt::format("{} leg(s) fly farther than {:.0f} m from every pilot ({:.0f} m of the route)", l.legs_beyond_vlos,
                     s.vlos_max_distance_m, l.beyond_vlos_m));
}

void print_rth(const coverage::ReturnToHome& h, bool quiet) {
  const auto& s = h.settings;
  if (!quiet) {
    fmt::print("home: {}\n", h.home_source);
    // 0 means the route's own altitude already clears every way home: "0.0 m" alone reads as a bug.
    const std::string least = h.min_safe_rth_altitude_m > 0.0
                                  ? fmt::format("{:.1f} m", h.min_safe_rth_altitude_m)
                                  : std::string("any (from every point the aircraft can fly home at its own altitude)");
    fmt::print(
        "return to home: {} at {:g} m above home: unsafe from {:.1f} % of the route (clearance {:g} m); minimum safe RTH "
        "altitude {}",
        coverage::rth_behaviour_name(s.behaviour), s.altitude_m, 100.0 * h.unsafe_share, s.clearance_m, least);
    if (h.unsafe_samples > 0)
      fmt::print("; worst from ({:.1f}, {:.1f}, {:.1f}), needs {:.1f} m", h.worst.at.x(), h.worst.at.y(), h.worst.at.z(),
                 h.worst.safe_rth_altitude_m);
    fmt::print("\n");
  }
  if (h.unsafe_samples > 0)
    warn(fmt::format("return to home at {:g} m is unsafe from {:.1f} % of the route; {:.1f} m would be safe", s.altitude_m,
                     100.0 * h.unsafe_share, h.min_safe_rth_altitude_m));
}

// Both checks, by `los(pilots, radios, settings)` and `rth(home, settings)` over whatever route
// the caller has.
template <class Los, class Rth>
SightResults run_checks(const SightOptions& o, const site::Site& site, const site::LoadedPlan& plan,
                        const std::string& home_option, double clearance_m, bool quiet, const std::string& file, Los los,
                        Rth rth) {
  SightResults r;
  PlacedSight p = place_sight(o, site, plan, home_option);
  if (o.any_observer()) {
    const coverage::LineOfSightSettings s = los_settings(o, p.radios, p.pilots);
    r.los = los(p.pilots, p.radios, s);
    print_los(*r.los, p.pilots.size(), file, quiet);
  }
  if (o.rth_altitude_m) {
    r.rth = rth(p.home->position, rth_settings(o, clearance_m));
    r.rth->home_source = p.home->source;
    print_rth(*r.rth, quiet);
  }
  return r;
}

}  // namespace

SightResults run_sight(const SightOptions& o, const site::Site& site, const site::LoadedPlan& plan,
                       const std::string& home_option, const std::vector<Vec3>& route, bool closed, double clearance_m,
                       bool quiet, const coverage::Target* heights) {
  return run_checks(
      o, site, plan, home_option, clearance_m, quiet, "coverage.json",
      [&](const auto& pilots, const auto& radios, const auto& s) {
        return coverage::line_of_sight(site.scene, route, closed, pilots, radios, s);
      },
      [&](const Vec3& home, const coverage::RthSettings& s) {
        return coverage::return_to_home(site.scene, route, closed, home, s, heights && heights->is_raster() ? heights : nullptr);
      });
}

SightResults run_path_sight(const SightOptions& o, const site::Site& site, const site::LoadedPlan& plan,
                            const std::string& home_option, const std::vector<coverage::FlownPath>& paths, double clearance_m,
                            bool quiet, const std::string& file, const coverage::Target* heights) {
  return run_checks(
      o, site, plan, home_option, clearance_m, quiet, file,
      [&](const auto& pilots, const auto& radios, const auto& s) {
        return coverage::line_of_sight_along(site.scene, paths, pilots, radios, s);
      },
      [&](const Vec3& home, const coverage::RthSettings& s) {
        return coverage::return_to_home_along(site.scene, paths, home, s, heights && heights->is_raster() ? heights : nullptr);
      });
}

}  // namespace vantage::cli
