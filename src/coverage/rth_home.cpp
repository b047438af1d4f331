#include "vantage/coverage/rth_home.hpp"

#include <fmt/format.h>

#include <sstream>
#include <vector>

#include "vantage/core/error.hpp"

namespace vantage::coverage {

namespace {

// The surface under (x, y), or an error naming what stood there.
double surface_z(const site::Site& site, double x, double y, const std::string& what) {
  const auto top = site.scene.top_surface(x, y);
  if (!top)
    throw_usage_error(
        fmt::format("{} ({:.2f}, {:.2f}) has no surface under it (outside the site or over a hole) to stand home on; give `home`",
                    what, x, y));
  return top->position.z();
}

// "LAT,LON[,ALT]" of --home as numbers; empty for the keywords.
std::vector<double> home_numbers(const std::string& text) {
  std::vector<double> v;
  std::stringstream in(text);
  std::string part;
  while (std::getline(in, part, ',')) {
    try {
      std::size_t used = 0;
      v.push_back(std::stod(part, &used));
      if (used != part.size()) return {};
    } catch (const std::exception&) {
      return {};
    }
  }
  return v.size() == 2 || v.size() == 3 ? v : std::vector<double>{};
}

}  // namespace

RthHome rth_home(const site::Site& site, const site::LoadedPlan& plan, const std::string& home_option) {
  RthHome h;
  const std::string given = home_option.empty() ? "the plan's home" : "--home " + home_option;
  if (plan.report.home_local) {
    h.position = *plan.report.home_local;
    h.source = fmt::format("{} (z {:.2f}, as used for the plan's relative altitudes)", given, h.position.z());
    return h;
  }
  const io::Georeference* georef = site.georeference();
  if (plan.plan && plan.plan->home && georef) {
    const io::HomePosition& hp = *plan.plan->home;
    h.position = georef->local_from_wgs84(hp.lat_deg, hp.lon_deg, hp.alt_amsl_m.value_or(0.0));
    if (!hp.alt_amsl_m) h.position.z() = surface_z(site, h.position.x(), h.position.y(), given);
    h.source = fmt::format("{} at {:.7f}, {:.7f}{}", given, hp.lat_deg, hp.lon_deg,
                           hp.alt_amsl_m ? fmt::format(", {:.2f} m AMSL", *hp.alt_amsl_m) : ", on the surface");
    return h;
  }
  if (!plan.plan && !home_option.empty() && home_option != "first-waypoint") {
    const std::vector<double> v = home_numbers(home_option);
    if (v.empty())
      throw_usage_error("`home` " + home_option +
                        ": a waypoint CSV has no home of its own; give LAT,LON[,ALT] or first-waypoint");
    if (!georef) throw_usage_error("`home` LAT,LON needs a georeference (`crs`/`origin` or a <mesh>.georef.json sidecar)");
    h.position = georef->local_from_wgs84(v[0], v[1], v.size() == 3 ? v[2] : 0.0);
    if (v.size() == 2) h.position.z() = surface_z(site, h.position.x(), h.position.y(), "`home` " + home_option);
    h.source = "--home " + home_option;
    return h;
  }
  const Vec3& first = plan.waypoints.front().position;
  h.position = Vec3(first.x(), first.y(), surface_z(site, first.x(), first.y(), "the first waypoint"));
  h.source = fmt::format("the surface under the first waypoint ({:.2f}, {:.2f}, z {:.2f}){}", first.x(), first.y(),
                         h.position.z(), plan.plan ? ": the plan states no home" : ": a waypoint CSV has no home");
  return h;
}

}  // namespace vantage::coverage
