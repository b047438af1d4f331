#include "report_page.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <fstream>
#include <sstream>

#include "json_file.hpp"
#include "vantage/core/error.hpp"
#include "vantage/core/sha256.hpp"
#include "vantage/coverage/hole_remedy.hpp"
#include "vantage/report/svg_plot.hpp"

namespace vantage::report::detail {

namespace {
json optional_json(const fs::path& p) {
  std::error_code ec;
  if (!fs::is_regular_file(p, ec)) return nullptr;
  return read_json_file(p.string());
}

// A heatmap's .map.json sidecar (null when absent); without its "waypoints" unless `waypoints`.
json sidecar_json(const fs::path& p, bool waypoints) {
  std::error_code ec;
  if (waypoints || !fs::is_regular_file(p, ec)) return optional_json(p);
  std::ifstream in(p);
  if (!in) throw_io_error(p.string(), "cannot open");
  const json::parser_callback_t drop = [](int depth, json::parse_event_t event, json& parsed) {
    return !(depth == 1 && event == json::parse_event_t::key && parsed == "waypoints");
  };
  try {
    return json::parse(in, drop);
  } catch (const json::parse_error&) {
    throw_input_error(p.string(), 0, "malformed JSON");
  }
}
}  // namespace

std::string h(const std::string& s) { return xml_escape(s); }

int Csv::column(const std::string& name) const {
  const auto it = std::find(head.begin(), head.end(), name);
  return it == head.end() ? -1 : int(it - head.begin());
}

Csv read_csv(const fs::path& p) {
  Csv c;
  std::ifstream in(p);
  if (!in) return c;
  std::string line;
  auto split = [](const std::string& s) {
    std::vector<std::string> out;
    std::stringstream ss(s);
    std::string cell;
    while (std::getline(ss, cell, ',')) out.push_back(cell);
    return out;
  };
  if (!std::getline(in, line)) return c;
  c.head = split(line);
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    std::vector<double> row;
    for (const auto& cell : split(line)) {
      char* end = nullptr;
      const double v = std::strtod(cell.c_str(), &end);
      row.push_back(end != cell.c_str() ? v : NAN);  // text columns (segment, …) read as NaN
    }
    c.rows.push_back(std::move(row));
  }
  return c;
}

const Result* Page::sibling(const Result& r, ResultKind kind) const {
  for (const auto& o : all_)
    if (o.kind == kind && o.dir.parent_path() == r.dir.parent_path()) return &o;
  return nullptr;
}

double Page::target_for(const Result& r) const {
  if (options_.target_coverage) return *options_.target_coverage;
  if (const double t = section_of(r.kind).own_target(r); std::isfinite(t) && t > 0) return t;
  // An audit has no target of its own: the one the crew asked of the same site's plans.
  for (const ResultKind k : {ResultKind::kOptimize, ResultKind::kWaypoints, ResultKind::kFillGaps})
    if (const Result* s = sibling(r, k))
      if (const double t = section_of(k).own_target(*s); std::isfinite(t) && t > 0) return t;
  return kDefaultTarget;
}

Record record_from_json(ResultKind kind, const json& j, const std::string& path) {
  switch (kind) {
    case ResultKind::kAudit: return audit_summary_from_json(j, path);
    case ResultKind::kOptimize: return optimize_summary_from_json(j, path);
    case ResultKind::kWaypoints: return waypoints_record_from_json(j, path);
    case ResultKind::kFillGaps: return fill_gaps_record_from_json(j, path);
    case ResultKind::kTour: return tour_record_from_json(j, path);
    case ResultKind::kTrajectory: return trajectory_record_from_json(j, path);
    case ResultKind::kFleet: return fleet_record_from_json(j, path);
  }
  return audit_summary_from_json(j, path);  // not reached: every kind is listed
}

void coverage_part(double c, double target, std::vector<std::string>& parts, bool& ok) {
  if (!std::isfinite(c)) return;
  const bool met = c >= target;
  ok = ok && met;
  parts.push_back(fmt::format("coverage {} {} target {}", percent(c), met ? "≥" : "<", percent(target)));
}

Tile coverage_tile(const char* label, double c, const std::string& key, double target) {
  return {label, percent(c), key, c, std::isfinite(c) ? (c >= target ? 1 : -1) : 0, "target " + percent(target)};
}

const Section& section_of(ResultKind kind) {
  switch (kind) {
    case ResultKind::kAudit: return audit_section();
    case ResultKind::kOptimize: return optimize_section();
    case ResultKind::kWaypoints: return waypoints_section();
    case ResultKind::kFillGaps: return fill_gaps_section();
    case ResultKind::kTour: return tour_section();
    case ResultKind::kTrajectory: return trajectory_section();
    case ResultKind::kFleet: return fleet_section();
  }
  return audit_section();  // not reached: every kind is listed
}

Verdict verdict_of(bool ok, const std::vector<std::string>& parts) {
  std::string text;
  for (std::size_t k = 0; k < parts.size(); ++k) text += (k ? " · " : "") + parts[k];
  return {ok ? 1 : -1, text};
}

std::string Page::inputs(const json& list) {
  if (!list.is_array() || list.empty()) return "";
  std::vector<std::vector<Cell>> rows;
  for (const auto& e : list) {
    if (!e.is_string()) continue;
    const std::string name = e.get<std::string>();
    // Inputs are named as the command was given them (relative to where it ran): try that, the
    // report folder and the folders above it.
    fs::path found;
    std::error_code ec;
    std::vector<fs::path> tries = {fs::path(name)};
    for (fs::path d = fs::absolute(root_, ec); !d.empty(); d = d.parent_path()) {
      tries.push_back(d / name);
      if (d == d.parent_path()) break;
    }
    for (const auto& p : tries)
      if (fs::is_regular_file(p, ec)) {
        found = p;
        break;
      }
    if (found.empty()) {
      rows.push_back({Cell::text(name), Cell::text("–"), Cell::text("not found from here")});
      continue;
    }
    const std::string key = fs::weakly_canonical(found, ec).string();
    auto it = sha_.find(key);
    if (it == sha_.end()) it = sha_.emplace(key, sha256_file_hex(found.string())).first;
    const double bytes = double(fs::file_size(found, ec));
    rows.push_back({Cell::text(name), Cell::number(bytes, 0, "B"), {"<code>" + it->second + "</code>", NAN}});
  }
  return "<h4>Inputs</h4>" + table_html({"file", "size", "SHA-256"}, rows, "inputs");
}

// The run's parameters (the named keys of its file, nested objects flattened) and its inputs.
std::string Page::parameters_and_inputs(const json& j, std::initializer_list<const char*> keys) {
  json params = json::object();
  for (const char* k : keys)
    if (j.contains(k)) params[k] = j[k];
  return "<h4>Parameters</h4>" + parameters_html(params) + inputs(j.value("inputs", json::array()));
}

std::string Page::map(const Result& r, const std::string& png, const std::vector<MapMark>& marks, const std::string& caption) {
  const fs::path file = r.dir / png;
  std::error_code ec;
  if (!fs::is_regular_file(file, ec)) return "";
  // Holes too, unless the result marked its own (the audit's, from coverage.json): numbered
  // H1 … by area, with the nearest of the map's waypoints.
  const bool own_holes = std::any_of(marks.begin(), marks.end(), [](const MapMark& m) { return m.kind == "hole"; });
  // The sidecar's waypoints serve only those two: a map with markers of its own (an audit's) is
  // read without them (a plan's are several hundred bytes each in a DOM), and again with them
  // only when the sidecar has holes to mark that the result did not.
  const fs::path sidecar_file = fs::path(file).replace_extension(".map.json");
  json sidecar = sidecar_json(sidecar_file, marks.empty());
  if (!own_holes && !marks.empty() && sidecar.is_object() && sidecar.contains("holes") && sidecar["holes"].is_array() &&
      !sidecar["holes"].empty())
    sidecar = sidecar_json(sidecar_file, true);
  std::vector<MapMark> all = marks;
  // Without markers of its own a map still gets its numbered waypoints from the sidecar (in the
  // order the map numbers them: flight order for tours).
  if (all.empty() && sidecar.is_object() && sidecar.contains("waypoints"))
    for (const auto& w : sidecar["waypoints"]) {
      const std::string n = fixed(jnum(w, "number"), 0);
      const bool added = w.value("added", false);
      all.push_back(
          {jnum(w, "x"),
           jnum(w, "y"),
           n,
           added ? "added" : "waypoint",
           (added ? "added waypoint " : "waypoint ") + n,
           {fmt::format("x {}, y {}, z {} m", fixed(jnum(w, "x"), 1), fixed(jnum(w, "y"), 1), fixed(jnum(w, "z"), 1))}});
    }
  if (!own_holes && sidecar.is_object() && sidecar.contains("holes") && sidecar["holes"].is_array()) {
    const json wps = sidecar.value("waypoints", json::array());
    std::vector<Vec3> xyz;
    for (const auto& w : wps) xyz.emplace_back(jnum(w, "x"), jnum(w, "y"), 0.0);
    const auto& holes = sidecar["holes"];
    for (std::size_t k = 0; k < holes.size(); ++k) {
      const json c = holes[k].value("centroid", json::array());
      if (c.size() < 2 || !c[0].is_number() || !c[1].is_number()) continue;
      const double x = c[0].get<double>(), y = c[1].get<double>();
      std::vector<std::string> info = {fmt::format("area {} m²", fixed(jnum(holes[k], "area_m2"), 0)),
                                       fmt::format("centroid {:.1f}, {:.1f}", x, y)};
      std::string nearest;
      if (const auto n = coverage::nearest_in_xy(xyz, Vec2(x, y)))
        nearest = fmt::format("nearest waypoint {} at {:.0f} m", fixed(jnum(wps[n->index], "number"), 0), n->distance_m);
      if (!nearest.empty()) info.push_back(nearest);
      all.push_back({x, y, "H" + std::to_string(k + 1), "hole", fmt::format("hole {} (rank by area)", k + 1), info});
    }
  }
  return map_viewer_html(assets_, file, sidecar, all, r.anchor + "-" + fs::path(png).stem().string(), caption);
}

std::string Page::file_links(const Result& r, const std::vector<std::string>& names) const {
  std::string o;
  std::error_code ec;
  for (const auto& n : names)
    if (fs::is_regular_file(r.dir / n, ec)) o += (o.empty() ? "" : " · ") + assets_.link(r.dir / n, n);
  return o.empty() ? "" : "<p class=\"files\">files: " + o + "</p>\n";
}

// Seen and unique area per waypoint, sorted by unique area (largest first): the bars at the right
// end are the waypoints that add least, the first to move or drop.
std::string Page::per_waypoint_chart(const std::vector<WaypointArea>& wps, const std::string& id) {
  if (wps.empty()) return "";
  struct W {
    std::size_t number;
    double seen, unique;
  };
  std::vector<W> w;
  for (const WaypointArea& a : wps) {
    if (!std::isfinite(a.seen_m2)) return "";
    w.push_back({a.number, a.seen_m2, a.unique_m2});
  }
  std::stable_sort(w.begin(), w.end(), [](const W& a, const W& b) { return a.unique > b.unique; });
  const std::size_t least = std::max<std::size_t>(1, std::size_t(std::ceil(kLeastAddingShare * double(w.size()))));
  // Ties with the last of them are marked too: which of equal waypoints to drop is no choice.
  const double mark_at_or_below = w[w.size() - least].unique;
  // A long plan: the largest and the smallest (the first to move or drop), not every bar.
  const std::size_t all = w.size();
  if (all > kMaxListedWaypoints)
    w.erase(w.begin() + static_cast<std::ptrdiff_t>(kMaxListedWaypoints / 2),
            w.end() - static_cast<std::ptrdiff_t>(kMaxListedWaypoints / 2));
  // Two charts in the same order: unique area is often a few per cent of the seen area and would
  // vanish inside its bar.
  std::vector<SvgBar> unique, seen;
  for (std::size_t k = 0; k < w.size(); ++k) {
    const bool marked = w[k].unique <= mark_at_or_below;
    const std::string tip = fmt::format("waypoint {}: unique {:.0f} m², seen {:.0f} m²{}", w[k].number, w[k].unique, w[k].seen,
                                        marked ? " (adds least: move or drop it first)" : "");
    unique.push_back({std::to_string(w[k].number), w[k].unique, -1.0, marked, tip});
    seen.push_back({std::to_string(w[k].number), w[k].seen, -1.0, marked, tip});
  }
  SvgChart c;
  c.title = all > w.size()
                ? fmt::format("Unique area per waypoint, the {0} largest and the {0} smallest of {1} (red: adds least)",
                              w.size() / 2, all)
                : std::string("Unique area per waypoint, largest first (red: adds least)");
  c.x_label = "waypoint";
  c.y_label = "m²";
  c.width_px = std::clamp(int(80 + 22 * w.size()), 560, 1300);
  c.value_format = "{:.0f}";
  SvgChart cs = c;
  cs.title = "Seen area per waypoint, same order";
  return "<div class=\"plots\"><div class=\"plot\" data-plot=\"" + h(id) + "-unique\">" + svg_bar_chart(unique, c) +
         "</div><div class=\"plot\" data-plot=\"" + h(id) + "-seen\">" + svg_bar_chart(seen, cs) + "</div></div>\n";
}

std::vector<Vec3> Page::added_waypoints(const Result& fill) const {
  std::vector<Vec3> out;
  const Csv csv = read_csv(fill.dir / "waypoints.csv");
  const int cx = csv.column("x"), cy = csv.column("y"), cz = csv.column("z");
  if (cx < 0 || cy < 0 || cz < 0) return out;
  for (const std::size_t k : fill.as<FillGapsRecord>().inserted_at) {
    if (k < csv.rows.size() && csv.rows[k].size() > std::size_t(std::max({cx, cy, cz})))
      out.emplace_back(csv.rows[k][std::size_t(cx)], csv.rows[k][std::size_t(cy)], csv.rows[k][std::size_t(cz)]);
  }
  return out;
}

// An area histogram of a result file ({"edges": […], "area_m2": […]}) as a bar chart; "" when absent.
std::string histogram_plot(const json& hist, const std::string& id, const std::string& unit, const std::string& title,
                           const std::string& x_label, int width_px) {
  if (!hist.is_object() || !hist.contains("edges") || !hist.contains("area_m2")) return "";
  const auto& edges = hist["edges"];
  const auto& area = hist["area_m2"];
  std::vector<SvgBar> bars;
  for (std::size_t k = 0; k + 1 < edges.size() && k < area.size(); ++k) {
    const double lo = edges[k].get<double>(), hi = edges[k + 1].get<double>(), a = area[k].get<double>();
    bars.push_back({fmt::format("{:g}", lo), a, -1.0, false, fmt::format("{:g}–{:g} {}: {:.0f} m²", lo, hi, unit, a)});
  }
  SvgChart c;
  c.title = title;
  c.x_label = x_label;
  c.y_label = "m²";
  c.value_format = "{:.0f}";
  c.width_px = width_px;
  return "<div class=\"plot\" data-plot=\"" + h(id) + "\">" + svg_bar_chart(bars, c) + "</div>";
}

// Thins a profile to at most kMaxProfilePoints, keeping the first and last.
void thin(SvgSeries& s) {
  if (s.x.size() <= kMaxProfilePoints) return;
  const std::size_t stride = (s.x.size() + kMaxProfilePoints - 1) / kMaxProfilePoints;
  SvgSeries t{s.name, {}, {}, s.points, s.line, {}};
  for (std::size_t i = 0; i < s.x.size(); i += stride) t.x.push_back(s.x[i]), t.y.push_back(s.y[i]);
  if (t.x.back() != s.x.back()) t.x.push_back(s.x.back()), t.y.push_back(s.y.back());
  s = std::move(t);
}

std::string profile_plots(const std::vector<SvgSeries>& altitude, const std::vector<SvgSeries>& speed) {
  std::ostringstream o;
  SvgChart a;
  a.title = "Altitude over distance";
  a.x_label = "distance along the path, m";
  a.y_label = "z, m";
  a.width_px = 620;
  SvgChart s = a;
  s.title = "Speed over distance";
  s.y_label = "m/s";
  s.y_from_zero = true;
  o << "<div class=\"plots\"><div class=\"plot\" data-plot=\"altitude\">" << svg_line_chart(altitude, a)
    << "</div><div class=\"plot\" data-plot=\"speed\">" << svg_line_chart(speed, s) << "</div></div>";
  return o.str();
}

std::string comparison_table(const json& cmp) {
  if (!cmp.is_array() || cmp.empty() || !cmp[0].is_object()) return "";
  std::vector<std::string> head;
  for (auto it = cmp[0].begin(); it != cmp[0].end(); ++it) head.push_back(it.key());
  std::vector<std::vector<Cell>> rows;
  for (const auto& row : cmp) {
    std::vector<Cell> cells;
    for (const auto& k : head) {
      const json v = row.value(k, json());
      cells.push_back(v.is_number() ? Cell::number(v.get<double>(), v.is_number_integer() ? 0 : 3)
                                    : Cell::text(v.is_string() ? v.get<std::string>() : v.dump()));
    }
    rows.push_back(std::move(cells));
  }
  return "<h4>Methods compared (same problem, same metrics)</h4>" + table_html(head, rows, "sortable comparison");
}

}  // namespace vantage::report::detail
