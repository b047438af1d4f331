#include "vantage/io/plan_resolve.hpp"

#include <fmt/format.h>

#include "io/flight_plan/formats.hpp"
#include "vantage/core/error.hpp"

namespace vantage::io {
namespace {

// Centimetres: what a report line about heights needs.
std::string fixed(double v) { return fmt::format("{:.2f}", v); }

std::optional<double> surface_at(const SurfaceQuery& surface_z, double x, double y) {
  return surface_z ? surface_z(x, y) : std::nullopt;
}

AltitudeReference reference_of(AltitudeFrame frame) {
  switch (frame) {
    case AltitudeFrame::kAmsl: return AltitudeReference::kAmsl;
    case AltitudeFrame::kRelativeToHome: return AltitudeReference::kRelativeToHome;
    case AltitudeFrame::kAboveTerrain:
    case AltitudeFrame::kClampToGround: return AltitudeReference::kAboveTerrain;
    case AltitudeFrame::kLocal: return AltitudeReference::kLocal;
  }
  return AltitudeReference::kLocal;
}

const char* kNoCrs = "plan is in lat/lon but the input has no CRS; give `crs`/`origin`";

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

// --- resolve_plan ---

// The plan-wide checks and notes, before any waypoint is placed.
void check_plan_inputs(const FlightPlan& plan, const Georeference* georef, ResolveReport& rep) {
  bool geographic = false, terrain = false;
  for (const PlanItem& item : plan.items) {
    geographic = geographic || item.position == PositionKind::kGeographic;
    terrain = terrain || (item.has_position() && item.frame == AltitudeFrame::kAboveTerrain);
  }
  if (geographic && !georef) throw_input_error(plan.source_path, 0, kNoCrs);
  if (georef) {
    if (geographic) require_metric(*georef);
    rep.notes.push_back(vertical_note(*georef));
  }
  if (terrain) {
    rep.notes.push_back(
        "above-terrain altitudes are resolved against the input's surface, not the terrain model "
        "the planner or autopilot used");
  }
}

// The home of a plan being audited, found on first use: only relative items need one, and a
// plan without any must not fail for want of a home.
class PlanHome {
 public:
  PlanHome(const FlightPlan& plan, const Georeference* georef, const SurfaceQuery& surface_z, ResolveReport& rep)
      : plan_(plan), georef_(georef), surface_z_(surface_z), rep_(rep) {}

  /// Local z of home; `label` names the waypoint that needs it in the error when there is none.
  double z(const std::string& label) {
    if (!z_) z_ = find(label);
    return *z_;
  }
  /// Where z() came from, for the waypoint descriptions.
  const std::string& text() const { return text_; }

 private:
  void fail(const std::string& message) const { throw_input_error(plan_.source_path, 0, message); }

  double find(const std::string& label) {
    if (!plan_.home) {
      fail("relative plan with no home: " + label +
           " is relative to home but the plan gives no home position; give `home` LAT,LON[,ALT] or `home` first-waypoint");
    }
    if (!georef_) fail(kNoCrs);
    const HomePosition& h = *plan_.home;
    Vec3 p = georef_->local_from_wgs84(h.lat_deg, h.lon_deg, h.alt_amsl_m.value_or(0.0));
    if (h.alt_amsl_m) {
      rep_.home_source = HomeSource::kPlan;
      text_ = "z " + fixed(p.z()) + " from the plan's home, " + fixed(*h.alt_amsl_m) + " m AMSL";
    } else {
      const auto s = surface_at(surface_z_, p.x(), p.y());
      if (!s) {
        fail("relative plan: the plan gives no home altitude and there is no surface under home (" + fixed(p.x()) + ", " +
             fixed(p.y()) + ")");
      }
      p.z() = *s;
      rep_.home_source = HomeSource::kSurface;
      text_ = "z " + fixed(p.z()) + " of the surface under the plan's home";
    }
    rep_.home_local = p;
    return p.z();
  }

  const FlightPlan& plan_;
  const Georeference* georef_;
  const SurfaceQuery& surface_z_;
  ResolveReport& rep_;
  std::optional<double> z_;
  std::string text_;
};

// What one position item's altitude is added to, and the report line saying so. `xy` is the
// item's local position (z unused).
ResolvedAltitude resolve_altitude(const PlanItem& item, const Vec3& xy, const std::string& label, double origin_u, PlanHome& home,
                                  const SurfaceQuery& surface_z, const std::string& file) {
  ResolvedAltitude r;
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
      r.base_z_m = home.z(label);
      r.description = alt + " above home (" + home.text() + ")";
      break;
    case AltitudeFrame::kAboveTerrain:
    case AltitudeFrame::kClampToGround: {
      const bool clamp = item.frame == AltitudeFrame::kClampToGround;
      const auto s = surface_at(surface_z, xy.x(), xy.y());
      if (!s) {
        throw_input_error(file, 0,
                          label + ": no surface under (" + fixed(xy.x()) + ", " + fixed(xy.y()) + ") for an " +
                              (clamp ? "clamp-to-ground" : "above-terrain") + " altitude");
      }
      r.base_z_m = *s;
      r.description = clamp ? "on the surface (z " + fixed(*s) + "; the plan's altitude is ignored)"
                            : alt + " above the surface (z " + fixed(*s) + ")";
      break;
    }
    case AltitudeFrame::kLocal:
      r.base_z_m = 0.0;
      r.description = "local z " + fixed(item.altitude_m);
      break;
  }
  return r;
}

// --- plan_from_waypoints ---

AltitudeFrame usable_frame(AltitudeFrame f) { return f == AltitudeFrame::kClampToGround ? AltitudeFrame::kAmsl : f; }

// Starts the exported plan from the template's home, notes and source; returns the indices of
// the template's position items.
std::vector<std::size_t> start_from_template(FlightPlan& out, const FlightPlan* template_plan) {
  std::vector<std::size_t> positions;
  if (!template_plan) return positions;
  out.home = template_plan->home;
  out.speed_mps = template_plan->speed_mps;  // WPML's autoFlightSpeed, QGC's hoverSpeed, Litchi's speeds
  out.notes = template_plan->notes;
  out.source_format = template_plan->source_format;
  out.source_path = template_plan->source_path;
  out.source_document = template_plan->source_document;
  for (std::size_t i = 0; i < template_plan->items.size(); ++i) {
    if (template_plan->items[i].has_position()) positions.push_back(i);
  }
  return positions;
}

// Fills out.items and returns the indices ("slots") that receive the waypoints, in order: the
// template's items one for one when the counts match, else its prefix and suffix around new
// NAV_WAYPOINT items.
std::vector<std::size_t> lay_out_items(FlightPlan& out, const FlightPlan* template_plan,
                                       const std::vector<std::size_t>& template_positions, std::size_t count,
                                       const Georeference* georef) {
  std::vector<std::size_t> slots;
  if (template_plan && template_positions.size() == count) {
    out.items = template_plan->items;
    return template_positions;
  }
  AltitudeFrame new_item_frame = georef ? AltitudeFrame::kAmsl : AltitudeFrame::kLocal;
  if (!template_positions.empty()) new_item_frame = usable_frame(template_plan->items[template_positions.front()].frame);
  const auto& tpl_items = template_plan ? template_plan->items : std::vector<PlanItem>{};
  const std::size_t first = template_positions.empty() ? tpl_items.size() : template_positions.front();
  const std::size_t last = template_positions.empty() ? tpl_items.size() : template_positions.back() + 1;
  out.items.assign(tpl_items.begin(), tpl_items.begin() + static_cast<std::ptrdiff_t>(first));
  for (std::size_t k = 0; k < count; ++k) {
    PlanItem item;
    item.mav_command = detail::kMavCmdNavWaypoint;
    item.frame = new_item_frame;
    slots.push_back(out.items.size());
    out.items.push_back(item);
  }
  out.items.insert(out.items.end(), tpl_items.begin() + static_cast<std::ptrdiff_t>(last), tpl_items.end());
  return slots;
}

// The frame of each slot; lat/lon frames need a projected georeference.
std::vector<AltitudeFrame> export_frames(const FlightPlan& out, const std::vector<std::size_t>& slots,
                                         std::optional<AltitudeFrame> frame, const Georeference* georef) {
  std::vector<AltitudeFrame> frames;
  for (const std::size_t s : slots) {
    const AltitudeFrame f = frame ? *frame : usable_frame(out.items[s].frame);
    if (f != AltitudeFrame::kLocal) {
      if (!georef) throw_usage_error("writing a lat/lon plan needs the input's CRS; give `crs`/`origin`");
      require_metric(*georef);
    }
    frames.push_back(f);
  }
  return frames;
}

// Local z of home for relative items: the plan's home (its altitude, else the surface under
// it, which then becomes its altitude), else the surface under waypoint 1, set as home.
double export_home_z(FlightPlan& out, const Vec3& first_waypoint, const Georeference& georef, const SurfaceQuery& surface_z) {
  if (out.home) {
    const HomePosition& h = *out.home;
    const Vec3 p = georef.local_from_wgs84(h.lat_deg, h.lon_deg, h.alt_amsl_m.value_or(0.0));
    if (h.alt_amsl_m) return p.z();
    const auto s = surface_at(surface_z, p.x(), p.y());
    if (!s) throw Error(ErrorCategory::kInput, "relative plan: no home altitude and no surface under home");
    out.home->alt_amsl_m = georef.wgs84_from_local(Vec3(p.x(), p.y(), *s)).z();
    return *s;
  }
  const Vec3& p0 = first_waypoint;
  const auto s = surface_at(surface_z, p0.x(), p0.y());
  if (!s) {
    throw Error(ErrorCategory::kInput,
                "relative plan with no home: no home in the template and no surface under waypoint 1 to take off from");
  }
  const Vec3 g = georef.wgs84_from_local(Vec3(p0.x(), p0.y(), *s));
  out.home = HomePosition{g.x(), g.y(), g.z()};
  out.notes.push_back("home set to the surface under waypoint 1 (z " + fixed(*s) + ")");
  return *s;
}

// Writes waypoint `k` (0-based) into `item` in frame `f`.
void place_waypoint_numbers(PlanItem& item, const Waypoint& w, std::size_t k, AltitudeFrame f, const Georeference* georef,
                            double home_z, const SurfaceQuery& surface_z) {
  item.frame = f;
  item.yaw_deg = w.yaw_deg;
  item.pitch_deg = w.pitch_deg;
  item.roll_deg = w.roll_deg;
  item.yaw_source = w.yaw_source, item.pitch_source = w.pitch_source, item.roll_source = w.roll_source;
  // A waypoint without a speed of its own flies the template item's (Litchi speed, WPML
  // waypointSpeed): resolve_plan does not copy speeds onto waypoints.
  if (w.speed_mps) item.speed_mps = w.speed_mps;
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
    case AltitudeFrame::kAmsl: item.altitude_m = amsl_m; break;
    case AltitudeFrame::kRelativeToHome: item.altitude_m = w.position.z() - home_z; break;
    case AltitudeFrame::kAboveTerrain: {
      const auto s = surface_at(surface_z, w.position.x(), w.position.y());
      if (!s) {
        throw Error(ErrorCategory::kInput, "waypoint " + std::to_string(k + 1) + ": no surface under (" + fixed(w.position.x()) +
                                               ", " + fixed(w.position.y()) + ") for an above-terrain altitude");
      }
      item.altitude_m = w.position.z() - *s;
      break;
    }
    case AltitudeFrame::kLocal:
    case AltitudeFrame::kClampToGround: item.altitude_m = w.position.z(); break;
  }
}

// A waypoint the caller did not move keeps the template's own numbers: the projection's round
// trip (a fraction of a millimetre through datum shifts such as RD New's) must not rewrite every
// coordinate of a plan that is only passed through. Below these it is the same point.
constexpr double kSameDeg = 1e-8;    // about 1 mm
constexpr double kSameAlt_m = 1e-3;  // 1 mm

void keep_unmoved_numbers(PlanItem& item, const PlanItem& before, AltitudeFrame f) {
  if (before.position != item.position || before.frame != f) return;
  if (item.position == PositionKind::kGeographic && std::fabs(item.lat_deg - before.lat_deg) < kSameDeg &&
      std::fabs(item.lon_deg - before.lon_deg) < kSameDeg) {
    item.lat_deg = before.lat_deg;
    item.lon_deg = before.lon_deg;
  }
  if (std::fabs(item.altitude_m - before.altitude_m) < kSameAlt_m) item.altitude_m = before.altitude_m;
}

void place_waypoint(PlanItem& item, const Waypoint& w, std::size_t k, AltitudeFrame f, const Georeference* georef, double home_z,
                    const SurfaceQuery& surface_z) {
  const PlanItem before = item;  // the template's item (no position for a new one)
  place_waypoint_numbers(item, w, k, f, georef, home_z, surface_z);
  keep_unmoved_numbers(item, before, f);
}

}  // namespace

std::vector<Waypoint> resolve_plan(const FlightPlan& plan, const Georeference* georef, const SurfaceQuery& surface_z,
                                   ResolveReport* report) {
  ResolveReport local_report;
  ResolveReport& rep = report ? *report : local_report;
  rep = ResolveReport{};
  rep.notes = plan.notes;
  check_plan_inputs(plan, georef, rep);
  const double origin_u = georef ? georef->origin().z() : 0.0;
  PlanHome home(plan, georef, surface_z, rep);
  std::vector<Waypoint> out;
  // Reserved: a million-waypoint plan would otherwise hold up to twice its waypoints while growing.
  out.reserve(plan.position_count());
  rep.waypoints.reserve(out.capacity());
  for (std::size_t i = 0; i < plan.items.size(); ++i) {
    const PlanItem& item = plan.items[i];
    if (!item.has_position()) continue;
    const std::string label =
        "waypoint " + std::to_string(out.size() + 1) + (item.source_location.empty() ? "" : " (" + item.source_location + ")");
    Vec3 p = item.position == PositionKind::kGeographic ? georef->local_from_wgs84(item.lat_deg, item.lon_deg, item.altitude_m)
                                                        : Vec3(item.x_m, item.y_m, 0.0);
    ResolvedAltitude r = resolve_altitude(item, p, label, origin_u, home, surface_z, plan.source_path);
    r.item_index = i;
    p.z() = r.base_z_m + (item.frame == AltitudeFrame::kClampToGround ? 0.0 : item.altitude_m);
    Waypoint w;
    w.position = p;
    w.yaw_deg = item.yaw_deg;
    w.pitch_deg = item.pitch_deg;
    w.roll_deg = item.roll_deg;
    w.yaw_source = item.yaw_source, w.pitch_source = item.pitch_source, w.roll_source = item.roll_source;
    w.altitude_reference = r.reference;
    out.push_back(w);
    rep.waypoints.push_back(std::move(r));
  }
  if (out.empty()) throw_input_error(plan.source_path, 0, "empty plan: no item with a position");
  return out;
}

FlightPlan plan_from_waypoints(const std::vector<Waypoint>& waypoints, const FlightPlan* template_plan,
                               const Georeference* georef, const SurfaceQuery& surface_z, std::optional<AltitudeFrame> frame) {
  if (waypoints.empty()) throw Error(ErrorCategory::kInput, "no waypoints to export");
  if (frame == AltitudeFrame::kClampToGround) {
    throw_usage_error("clamp-to-ground cannot hold a waypoint's height; choose AMSL, relative or above-terrain");
  }
  FlightPlan out;
  const std::vector<std::size_t> template_positions = start_from_template(out, template_plan);
  const std::vector<std::size_t> slots = lay_out_items(out, template_plan, template_positions, waypoints.size(), georef);
  const std::vector<AltitudeFrame> frames = export_frames(out, slots, frame, georef);
  double home_z = 0.0;
  for (const AltitudeFrame f : frames) {
    // export_frames has checked that a lat/lon frame has its georeference.
    if (f == AltitudeFrame::kRelativeToHome) {
      home_z = export_home_z(out, waypoints.front().position, *georef, surface_z);
      break;
    }
  }
  for (std::size_t k = 0; k < slots.size(); ++k) {
    place_waypoint(out.items[slots[k]], waypoints[k], k, frames[k], georef, home_z, surface_z);
  }
  return out;
}

}  // namespace vantage::io
