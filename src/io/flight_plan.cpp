#include "vantage/io/flight_plan.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <ostream>
#include <string>
#include <vector>

#include "io/flight_plan/formats.hpp"
#include "io/input_text.hpp"
#include "vantage/core/error.hpp"
#include "vantage/io/atomic_file.hpp"

namespace vantage::io {
namespace {

// The CLI's names of the formats, and the one other name each may go by.
struct FormatName {
  PlanFormat format;
  std::string_view name;
  std::string_view alias;
};
constexpr FormatName kFormatNames[] = {
    {PlanFormat::kQgcPlan, "qgc", "plan"},   {PlanFormat::kWpl, "wpl", "waypoints"}, {PlanFormat::kKml, "kml", ""},
    {PlanFormat::kKmz, "kmz", ""},           {PlanFormat::kLitchiCsv, "litchi", ""}, {PlanFormat::kDjiWpml, "wpml", "dji"},
    {PlanFormat::kLocalCsv, "csv", "local"},
};

std::string extension_of(const std::string& path) { return detail::to_lower(std::filesystem::path(path).extension().string()); }

std::string first_line(std::string_view text) {
  for (const auto line : detail::lines_of(detail::strip_bom(text))) {
    const auto t = detail::trim(line);
    if (!t.empty()) return std::string(t);
  }
  return {};
}

PlanFormat zip_flavour(const std::string& path) {
  for (const std::string& name : detail::zip_entry_names(path)) {
    if (name == "wpmz/template.kml" || name == "wpmz/waylines.wpml") return PlanFormat::kDjiWpml;
  }
  return PlanFormat::kKmz;
}

PlanFormat csv_flavour(const std::string& line) {
  const std::string lower = detail::to_lower(line);
  return lower.find("latitude") != std::string::npos && lower.find("longitude") != std::string::npos ? PlanFormat::kLitchiCsv
                                                                                                     : PlanFormat::kLocalCsv;
}

std::string_view position_kind_name(PositionKind kind) {
  switch (kind) {
    case PositionKind::kNone: return "no position";
    case PositionKind::kGeographic: return "lat/lon";
    case PositionKind::kLocal: return "local x/y";
  }
  return "?";
}

}  // namespace

namespace detail {
bool parse_finite(std::string_view field, double& value) { return parse_number(field, value) && std::isfinite(value); }
}  // namespace detail

std::size_t FlightPlan::position_count() const {
  return static_cast<std::size_t>(std::count_if(items.begin(), items.end(), [](const PlanItem& i) { return i.has_position(); }));
}

std::optional<PlanFormat> plan_format_from_extension(const std::string& path) {
  const std::string ext = extension_of(path);
  if (ext == ".plan") return PlanFormat::kQgcPlan;
  if (ext == ".waypoints" || ext == ".txt" || ext == ".wpl") return PlanFormat::kWpl;
  if (ext == ".kml") return PlanFormat::kKml;
  if (ext == ".kmz") return PlanFormat::kKmz;
  if (ext == ".csv") return PlanFormat::kLocalCsv;
  return std::nullopt;
}

std::vector<PlanFormat> plan_formats_for_extension(const std::string& path) {
  const std::string ext = extension_of(path);
  if (ext == ".kmz") return {PlanFormat::kKmz, PlanFormat::kDjiWpml};
  if (ext == ".csv") return {PlanFormat::kLocalCsv, PlanFormat::kLitchiCsv};
  if (const auto f = plan_format_from_extension(path)) return {*f};
  return {};
}

PlanFormat plan_format_for_output(const std::string& path, std::optional<PlanFormat> input) {
  const std::vector<PlanFormat> choices = plan_formats_for_extension(path);
  if (choices.empty())
    throw_usage_error("`out_plan` " + path +
                      ": cannot tell the plan format (.plan, .waypoints, .kml, .kmz, .csv); give `plan_format` "
                      "qgc|wpl|kml|kmz|litchi|wpml|csv");
  if (choices.size() == 1 || !input) return choices.front();
  // A KML input written as .kmz stays KML, zipped.
  const PlanFormat kept = *input == PlanFormat::kKml ? PlanFormat::kKmz : *input;
  if (std::find(choices.begin(), choices.end(), kept) != choices.end()) return kept;
  const auto described = [](PlanFormat f) {
    return std::string(plan_format_description(f)) + " (" + std::string(plan_format_name(f)) + ")";
  };
  throw_usage_error("`out_plan` " + path + ": " + extension_of(path) + " is " + described(choices[0]) + " or " +
                    described(choices[1]) + ", and the input is " + described(*input) + "; give `plan_format` " +
                    std::string(plan_format_name(choices[0])) + " or `plan_format` " + std::string(plan_format_name(choices[1])));
}

PlanFormat detect_plan_format(const std::string& path) {
  const std::string ext = extension_of(path);
  if (ext == ".plan" || ext == ".mission") return PlanFormat::kQgcPlan;  // .mission: QGroundControl before 3.2
  if (ext == ".kml") return PlanFormat::kKml;
  if (ext == ".kmz") return zip_flavour(path);
  const std::string bytes = detail::read_file_bytes(path);
  const std::string line = first_line(bytes);
  if (ext == ".csv") return csv_flavour(line);
  if (line.rfind("QGC WPL", 0) == 0) return PlanFormat::kWpl;
  // No telling extension: sniff the content.
  if (detail::looks_like_zip(bytes)) return zip_flavour(path);
  if (!line.empty() && line.front() == '{') return PlanFormat::kQgcPlan;
  if (!line.empty() && line.front() == '<' && bytes.find("<kml") != std::string::npos) return PlanFormat::kKml;
  if (line.find(',') != std::string::npos) return csv_flavour(line);
  throw_input_error(path, 0,
                    "unknown flight-plan format (expected QGC .plan, QGC WPL 110 text, KML/KMZ, DJI WPML KMZ, "
                    "Litchi CSV or x,y,z CSV)");
}

std::optional<PlanFormat> plan_format_from_name(std::string_view name) {
  const std::string n = detail::to_lower(name);
  for (const FormatName& f : kFormatNames) {
    if (n == f.name || (!f.alias.empty() && n == f.alias)) return f.format;
  }
  return std::nullopt;
}

std::string_view plan_format_name(PlanFormat format) {
  for (const FormatName& f : kFormatNames) {
    if (f.format == format) return f.name;
  }
  return "?";
}

std::string_view plan_format_description(PlanFormat format) {
  switch (format) {
    case PlanFormat::kQgcPlan: return "a QGroundControl .plan";
    case PlanFormat::kWpl: return "MAVLink QGC WPL";
    case PlanFormat::kKml: return "KML";
    case PlanFormat::kKmz: return "a KMZ";
    case PlanFormat::kLitchiCsv: return "a Litchi CSV";
    case PlanFormat::kDjiWpml: return "a DJI WPML KMZ";
    case PlanFormat::kLocalCsv: return "the waypoint CSV x,y,z";
  }
  return "?";
}

std::string_view altitude_frame_name(AltitudeFrame frame) {
  switch (frame) {
    case AltitudeFrame::kAmsl: return "AMSL";
    case AltitudeFrame::kRelativeToHome: return "relative to home";
    case AltitudeFrame::kAboveTerrain: return "above terrain";
    case AltitudeFrame::kClampToGround: return "clamp to ground";
    case AltitudeFrame::kLocal: return "local z";
  }
  return "?";
}

bool plan_format_supports(PlanFormat format, PositionKind kind, AltitudeFrame frame) {
  using F = AltitudeFrame;
  if (kind == PositionKind::kNone) return true;
  if (format == PlanFormat::kLocalCsv) return kind == PositionKind::kLocal && frame == F::kLocal;
  if (kind != PositionKind::kGeographic) return false;
  switch (format) {
    case PlanFormat::kQgcPlan:
    case PlanFormat::kWpl: return frame == F::kAmsl || frame == F::kRelativeToHome || frame == F::kAboveTerrain;
    case PlanFormat::kKml:
    case PlanFormat::kKmz: return frame == F::kAmsl || frame == F::kAboveTerrain || frame == F::kClampToGround;
    case PlanFormat::kLitchiCsv: return frame == F::kRelativeToHome || frame == F::kAboveTerrain;
    // waylines.wpml has no AMSL mode (only WGS84 ellipsoidal heights, which need a geoid model)
    // and no above-ground mode outside mapping missions, so only takeoff-relative is honest.
    case PlanFormat::kDjiWpml: return frame == F::kRelativeToHome;
    case PlanFormat::kLocalCsv: break;
  }
  return false;
}

AltitudeFrame default_altitude_frame(PlanFormat format) {
  switch (format) {
    case PlanFormat::kLitchiCsv:
    case PlanFormat::kDjiWpml: return AltitudeFrame::kRelativeToHome;
    case PlanFormat::kLocalCsv: return AltitudeFrame::kLocal;
    default: return AltitudeFrame::kAmsl;
  }
}

FlightPlan read_flight_plan(const std::string& path, const PlanReadOptions& options) {
  const PlanFormat format = options.format ? *options.format : detect_plan_format(path);
  FlightPlan plan;
  switch (format) {
    case PlanFormat::kKmz: plan = detail::read_kmz(path, options); break;
    case PlanFormat::kDjiWpml: plan = detail::read_dji_wpml(path, options.budget); break;
    default: {
      const std::string text = detail::read_file_bytes(path);
      if (format == PlanFormat::kQgcPlan) plan = detail::read_qgc_plan(path, text);
      if (format == PlanFormat::kWpl) plan = detail::read_wpl(path, text);
      if (format == PlanFormat::kKml) plan = detail::read_kml(path, text, options);
      if (format == PlanFormat::kLitchiCsv) plan = detail::read_litchi_csv(path, text);
      if (format == PlanFormat::kLocalCsv) plan = detail::read_local_csv(path, text);
    }
  }
  plan.source_path = path;
  plan.source_format = format;
  if (plan.position_count() == 0) throw_input_error(path, 0, "empty plan: no item with a position");
  return plan;
}

std::vector<std::string> plan_write_losses(const FlightPlan& plan, PlanFormat format) {
  std::vector<std::string> out;
  const std::string to = std::string(plan_format_name(format));
  if (plan.source_format == PlanFormat::kQgcPlan && format != PlanFormat::kQgcPlan) {
    const detail::QgcExtras x = detail::qgc_extras(plan.source_document);
    if (x.fence_shapes > 0)
      out.push_back(to + " has no geofence: " + std::to_string(x.fence_shapes) + " geofence shape(s) dropped");
    if (x.rally_points > 0)
      out.push_back(to + " has no rally points: " + std::to_string(x.rally_points) + " rally point(s) dropped");
    if (x.complex_items > 0)
      out.push_back(std::to_string(x.complex_items) +
                    " survey/complex item(s) written as their waypoints (the pattern is not kept)");
  }
  const bool has_commands = format == PlanFormat::kQgcPlan || format == PlanFormat::kWpl;
  std::size_t commands = 0, actions = 0;
  for (const PlanItem& item : plan.items) {
    if (!item.has_position() && item.mav_command) ++commands;
    actions += item.camera_actions.size();
  }
  if (!has_commands && commands > 0)
    out.push_back(to + " has no commands: " + std::to_string(commands) +
                  " MAVLink command item(s) dropped (camera triggers, speed changes, ...)");
  const bool has_actions = format == PlanFormat::kLitchiCsv || format == PlanFormat::kDjiWpml;
  if (!has_actions && actions > 0)
    out.push_back(to + " stores no camera actions: " + std::to_string(actions) + " camera action(s) dropped");
  const bool any_speed = plan.speed_mps || std::any_of(plan.items.begin(), plan.items.end(),
                                                       [](const PlanItem& i) { return i.speed_mps.has_value(); });
  if (format == PlanFormat::kDjiWpml && !any_speed)
    out.push_back("wpml needs a flight speed and the plan states none: autoFlightSpeed written as " +
                  detail::format_number(kWpmlDefaultSpeed_mps) + " m/s");
  return out;
}

void write_flight_plan(const std::string& path, const FlightPlan& plan, PlanFormat format) {
  if (plan.position_count() == 0) {
    throw Error(ErrorCategory::kInput, path + ": empty plan: no item with a position to write", path);
  }
  for (std::size_t i = 0; i < plan.items.size(); ++i) {
    const PlanItem& item = plan.items[i];
    if (!plan_format_supports(format, item.position, item.frame)) {
      throw_usage_error(path + ": format '" + std::string(plan_format_name(format)) + "' cannot store item " +
                        std::to_string(i + 1) + " (" + std::string(position_kind_name(item.position)) + ", " +
                        std::string(altitude_frame_name(item.frame)) + "); export it in another altitude frame or format");
    }
  }
  const auto write_text = [&](const std::string& bytes) {
    write_file_atomically(path, [&](std::ostream& out) { out << bytes; });
  };
  switch (format) {
    case PlanFormat::kQgcPlan: write_text(detail::write_qgc_plan(plan)); break;
    case PlanFormat::kWpl: write_text(detail::write_wpl(plan)); break;
    case PlanFormat::kKml: write_text(detail::write_kml(plan)); break;
    case PlanFormat::kLitchiCsv: write_text(detail::write_litchi_csv(plan)); break;
    case PlanFormat::kLocalCsv: write_text(detail::write_local_csv(plan)); break;
    case PlanFormat::kKmz: write_path_atomically(path, [&](const std::string& tmp) { detail::write_kmz(plan, tmp); }); break;
    case PlanFormat::kDjiWpml:
      write_path_atomically(path, [&](const std::string& tmp) { detail::write_dji_wpml(plan, tmp); });
      break;
  }
}

}  // namespace vantage::io
