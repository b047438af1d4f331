#include "vantage/io/plan_resolve.hpp"

#include <cmath>
#include <cstdio>

#include "vantage/core/error.hpp"

namespace vantage::io {
namespace {

std::string fixed(double v, int decimals = 2) {
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%.*f", decimals, v);
  return buf;
}

std::optional<double> surface_at(const SurfaceQuery& surface_z, double x, double y) {
  return surface_z ? surface_z(x, y) : std::nullopt;
}

AltitudeReference reference_of(AltitudeFrame frame) {
  switch (frame) {
    case AltitudeFrame::kAmsl:
      return AltitudeReference::kAmsl;
    case AltitudeFrame::kRelativeToHome:
      return AltitudeReference::kRelativeToHome;
    case AltitudeFrame::kAboveTerrain:
    case AltitudeFrame::kClampToGround:
      return AltitudeReference::kAboveTerrain;
    case AltitudeFrame::kLocal:
      return AltitudeReference::kLocal;
  }
  return AltitudeReference::kLocal;
}

const char* kNoCrs = "plan is in lat/lon but the input has no CRS; give --crs/--origin";

void require_metric(const Georeference& georef) {
  if (georef.is_geographic()) {
    throw_usage_error("the input's CRS " + georef.crs_name() +
                      " is geographic (degrees); placing lat/lon waypoints needs a projected CRS");
  }
}

std::string vertical_note(const Georeference& georef) {
  const auto vertical = georef.vertical_crs_name();
  return "heights are metres above " + (vertical ? *vertical : "the vertical datum of " + georef.crs_name()) +
         ", taken as AMSL; no geoid model applied";
}

}  // namespace

std::vector<Waypoint> resolve_plan(const FlightPlan& plan, const Georeference* georef, const SurfaceQuery& surface_z,
                                   ResolveReport* report) {
  ResolveReport local_report;
  ResolveReport& rep = report ? *report : local_report;
  rep = ResolveReport{};
  rep.notes = plan.notes;
  const std::string& file = plan.source_path;
  const auto fail = [&](const std::string& message) { throw_input_error(file, 0, message); };

  bool geographic = false, terrain = false;
  for (const PlanItem& item : plan.items) {
    geographic = geographic || item.position == PositionKind::kGeographic;
    terrain = terrain || (item.has_position() && item.frame == AltitudeFrame::kAboveTerrain);
  }
  if (geographic && !georef) fail(kNoCrs);
  if (georef) {
    if (geographic) require_metric(*georef);
    rep.notes.push_back(vertical_note(*georef));
  }
  if (terrain) {
    rep.notes.push_back(
        "above-terrain altitudes are resolved against the input's surface, not the terrain model "
        "the planner or autopilot used");
  }
  const double origin_u = georef ? georef->origin().z() : 0.0;

  std::optional<double> home_z;
  std::string home_text;
  const auto home_height = [&](const std::string& label) {
    if (home_z) return *home_z;
    if (!plan.home) {
      fail("relative plan with no home: " + label +
           " is relative to home but the plan gives no home position; give the home/takeoff position");
    }
    if (!georef) fail(kNoCrs);
    const HomePosition& h = *plan.home;
    Vec3 p = georef->local_from_wgs84(h.lat_deg, h.lon_deg, h.alt_amsl_m.value_or(0.0));
    if (h.alt_amsl_m) {
      rep.home_source = HomeSource::kPlan;
      home_text = "z " + fixed(p.z()) + " from the plan's home, " + fixed(*h.alt_amsl_m) + " m AMSL";
    } else {
      const auto s = surface_at(surface_z, p.x(), p.y());
      if (!s) {
        fail("relative plan: the plan gives no home altitude and there is no surface under home (" + fixed(p.x()) +
             ", " + fixed(p.y()) + ")");
      }
      p.z() = *s;
      rep.home_source = HomeSource::kSurface;
      home_text = "z " + fixed(p.z()) + " of the surface under the plan's home";
    }
    rep.home_local = p;
    home_z = p.z();
    return *home_z;
  };

  std::vector<Waypoint> out;
  for (std::size_t i = 0; i < plan.items.size(); ++i) {
    const PlanItem& item = plan.items[i];
    if (!item.has_position()) continue;
    const std::string label = "waypoint " + std::to_string(out.size() + 1) +
                              (item.source_location.empty() ? "" : " (" + item.source_location + ")");
    Vec3 p;
    if (item.position == PositionKind::kGeographic) {
      p = georef->local_from_wgs84(item.lat_deg, item.lon_deg, item.altitude_m);
    } else {
      p = Vec3(item.x_m, item.y_m, 0.0);
    }
    ResolvedAltitude r;
    r.item_index = i;
    r.frame = item.frame;
    r.reference = reference_of(item.frame);
    r.plan_altitude_m = item.altitude_m;
    const std::string alt = fixed(item.altitude_m) + " m";
    switch (item.frame) {
      case AltitudeFrame::kAmsl:
        r.base_z_m = -origin_u;
        r.description = alt + " AMSL";
        break;
      case AltitudeFrame::kRelativeToHome:
        r.base_z_m = home_height(label);
        r.description = alt + " above home (" + home_text + ")";
        break;
      case AltitudeFrame::kAboveTerrain:
      case AltitudeFrame::kClampToGround: {
        const auto s = surface_at(surface_z, p.x(), p.y());
        if (!s) {
          fail(label + ": no surface under (" + fixed(p.x()) + ", " + fixed(p.y()) + ") for an " +
               (item.frame == AltitudeFrame::kClampToGround ? "clamp-to-ground" : "above-terrain") + " altitude");
        }
        r.base_z_m = *s;
        r.description = item.frame == AltitudeFrame::kClampToGround
                            ? "on the surface (z " + fixed(*s) + "; the plan's altitude is ignored)"
                            : alt + " above the surface (z " + fixed(*s) + ")";
        break;
      }
      case AltitudeFrame::kLocal:
        r.base_z_m = 0.0;
        r.description = "local z " + fixed(item.altitude_m);
        break;
    }
    p.z() = r.base_z_m + (item.frame == AltitudeFrame::kClampToGround ? 0.0 : item.altitude_m);
    Waypoint w;
    w.position = p;
    w.yaw_deg = item.yaw_deg;
    w.altitude_reference = r.reference;
    out.push_back(w);
    rep.waypoints.push_back(std::move(r));
  }
  if (out.empty()) fail("empty plan: no item with a position");
  return out;
}

FlightPlan plan_from_waypoints(const std::vector<Waypoint>& waypoints, const FlightPlan* template_plan,
                               const Georeference* georef, const SurfaceQuery& surface_z,
                               std::optional<AltitudeFrame> frame) {
  if (waypoints.empty()) throw Error(ErrorCategory::kInput, "no waypoints to export");
  if (frame == AltitudeFrame::kClampToGround) {
    throw_usage_error("clamp-to-ground cannot hold a waypoint's height; choose AMSL, relative or above-terrain");
  }
  FlightPlan out;
  std::vector<std::size_t> template_positions;
  if (template_plan) {
    out.home = template_plan->home;
    out.notes = template_plan->notes;
    out.source_format = template_plan->source_format;
    out.source_path = template_plan->source_path;
    out.source_document = template_plan->source_document;
    for (std::size_t i = 0; i < template_plan->items.size(); ++i) {
      if (template_plan->items[i].has_position()) template_positions.push_back(i);
    }
  }
  const auto usable = [](AltitudeFrame f) { return f == AltitudeFrame::kClampToGround ? AltitudeFrame::kAmsl : f; };

  // Items in output order; `slots` are those that receive the waypoints, in order.
  std::vector<std::size_t> slots;
  const bool one_for_one = template_plan && template_positions.size() == waypoints.size();
  AltitudeFrame new_item_frame = georef ? AltitudeFrame::kAmsl : AltitudeFrame::kLocal;
  if (!template_positions.empty()) new_item_frame = usable(template_plan->items[template_positions.front()].frame);
  if (one_for_one) {
    out.items = template_plan->items;
    slots = template_positions;
  } else {
    const auto& tpl_items = template_plan ? template_plan->items : std::vector<PlanItem>{};
    const std::size_t first = template_positions.empty() ? tpl_items.size() : template_positions.front();
    const std::size_t last = template_positions.empty() ? tpl_items.size() : template_positions.back() + 1;
    out.items.assign(tpl_items.begin(), tpl_items.begin() + static_cast<std::ptrdiff_t>(first));
    for (std::size_t k = 0; k < waypoints.size(); ++k) {
      PlanItem item;
      item.mav_command = 16;  // MAV_CMD_NAV_WAYPOINT
      item.frame = new_item_frame;
      slots.push_back(out.items.size());
      out.items.push_back(item);
    }
    out.items.insert(out.items.end(), tpl_items.begin() + static_cast<std::ptrdiff_t>(last), tpl_items.end());
  }

  std::vector<AltitudeFrame> frames;
  bool any_relative = false;
  for (const std::size_t s : slots) {
    const AltitudeFrame f = frame ? *frame : usable(out.items[s].frame);
    if (f != AltitudeFrame::kLocal) {
      if (!georef) throw_usage_error("writing a lat/lon plan needs the input's CRS; give --crs/--origin");
      require_metric(*georef);
    }
    any_relative = any_relative || f == AltitudeFrame::kRelativeToHome;
    frames.push_back(f);
  }

  const auto no_surface = [&](std::size_t k, const Vec3& p, const std::string& why) {
    throw Error(ErrorCategory::kInput, "waypoint " + std::to_string(k + 1) + ": no surface under (" + fixed(p.x()) +
                                           ", " + fixed(p.y()) + ") " + why);
  };
  double home_z = 0.0;
  if (any_relative) {
    if (out.home) {
      const HomePosition& h = *out.home;
      const Vec3 p = georef->local_from_wgs84(h.lat_deg, h.lon_deg, h.alt_amsl_m.value_or(0.0));
      if (h.alt_amsl_m) {
        home_z = p.z();
      } else {
        const auto s = surface_at(surface_z, p.x(), p.y());
        if (!s) throw Error(ErrorCategory::kInput, "relative plan: no home altitude and no surface under home");
        home_z = *s;
        out.home->alt_amsl_m = georef->wgs84_from_local(Vec3(p.x(), p.y(), *s)).z();
      }
    } else {
      const Vec3& p0 = waypoints.front().position;
      const auto s = surface_at(surface_z, p0.x(), p0.y());
      if (!s) {
        throw Error(
            ErrorCategory::kInput,
            "relative plan with no home: no home in the template and no surface under waypoint 1 to take off from");
      }
      home_z = *s;
      const Vec3 g = georef->wgs84_from_local(Vec3(p0.x(), p0.y(), *s));
      out.home = HomePosition{g.x(), g.y(), g.z()};
      out.notes.push_back("home set to the surface under waypoint 1 (z " + fixed(*s) + ")");
    }
  }

  for (std::size_t k = 0; k < slots.size(); ++k) {
    const Waypoint& w = waypoints[k];
    PlanItem& item = out.items[slots[k]];
    const AltitudeFrame f = frames[k];
    item.frame = f;
    item.yaw_deg = w.yaw_deg;
    if (item.source_location.empty()) item.source_location = "waypoint " + std::to_string(k + 1);
    double amsl_m = w.position.z();
    if (f == AltitudeFrame::kLocal) {
      item.position = PositionKind::kLocal;
      item.x_m = w.position.x();
      item.y_m = w.position.y();
    } else {
      const Vec3 g = georef->wgs84_from_local(w.position);
      item.position = PositionKind::kGeographic;
      item.lat_deg = g.x();
      item.lon_deg = g.y();
      amsl_m = g.z();
    }
    switch (f) {
      case AltitudeFrame::kAmsl:
        item.altitude_m = amsl_m;
        break;
      case AltitudeFrame::kRelativeToHome:
        item.altitude_m = w.position.z() - home_z;
        break;
      case AltitudeFrame::kAboveTerrain: {
        const auto s = surface_at(surface_z, w.position.x(), w.position.y());
        if (!s) no_surface(k, w.position, "for an above-terrain altitude");
        item.altitude_m = w.position.z() - *s;
        break;
      }
      case AltitudeFrame::kLocal:
      case AltitudeFrame::kClampToGround:
        item.altitude_m = w.position.z();
        break;
    }
  }
  return out;
}

}  // namespace vantage::io
