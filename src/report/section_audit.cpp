// The HTML report's section of the audit of a plan (coverage.json): coverage, GSD, holes, unsafe legs, line of sight.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <sstream>

#include "report_page.hpp"
#include "section_reconstruction.hpp"
#include "sight_html.hpp"
#include "vantage/coverage/hole_remedy.hpp"
#include "vantage/report/svg_plot.hpp"

namespace vantage::report::detail {

namespace {

// The listed holes of at least `area_m2`.
std::size_t big_holes(const AuditSummary& a, double area_m2) {
  return std::size_t(std::count_if(a.holes.begin(), a.holes.end(), [&](const HoleRecord& h) { return h.area_m2 >= area_m2; }));
}

class AuditSection final : public Section {
 public:
  Verdict verdict(const Page& page, const Result& r) const override {
    const AuditSummary& a = r.as<AuditSummary>();
    const double hole_m2 = page.options().hole_area_m2;
    std::vector<std::string> parts;
    bool ok = true;
    coverage_part(a.coverage, page.target_for(r), parts, ok);
    parts.push_back(fmt::format("worst GSD {} cm (p95), {} cm max", fixed(a.gsd_p95_cm, 2), fixed(a.gsd_max_cm, 2)));
    if (a.legs > 0) {
      ok = ok && a.unsafe_legs == 0;
      parts.push_back(fmt::format("{} of {} legs unsafe", a.unsafe_legs, a.legs));
    }
    const std::size_t big = big_holes(a, hole_m2);
    ok = ok && big == 0;
    parts.push_back(fmt::format("{}{} hole{} ≥ {} m² ({} in all)", big == a.holes.size() && big > 0 ? "≥ " : "", big,
                                big == 1 ? "" : "s", fixed(hole_m2, 0), a.hole_count));
    sight_verdict(r.j, a.legs, parts, ok);
    reconstruction_verdict(r.j, parts, ok);
    return verdict_of(ok, parts);
  }

  std::vector<Tile> tiles(const Page& page, const Result& r) const override {
    const AuditSummary& a = r.as<AuditSummary>();
    std::vector<Tile> t;
    t.push_back(coverage_tile("coverage", a.coverage, "coverage", page.target_for(r)));
    t.push_back({"covered", fmt::format("{} m²", fixed(a.covered_area_m2, 0)), "covered_area_m2", a.covered_area_m2, 0,
                 "of " + fixed(a.target_area_m2, 0) + " m²"});
    t.push_back({"best GSD, median", fixed(a.gsd_median_cm, 2) + " cm", "gsd_cm.median", a.gsd_median_cm, 0, ""});
    t.push_back({"worst GSD (p95)", fixed(a.gsd_p95_cm, 2) + " cm", "gsd_cm.p95", a.gsd_p95_cm, 0,
                 "max " + fixed(a.gsd_max_cm, 2) + " cm"});
    const double largest = a.holes.empty() ? 0.0 : a.holes.front().area_m2;
    t.push_back({"holes", std::to_string(a.hole_count), "hole_count", double(a.hole_count),
                 largest >= page.options().hole_area_m2 ? -1 : 1, "largest " + fixed(largest, 0) + " m²"});
    t.push_back({"unsafe legs", std::to_string(a.unsafe_legs), "unsafe_legs", double(a.unsafe_legs), a.unsafe_legs > 0 ? -1 : 1,
                 "clearance " + fixed(a.clearance_m, 1) + " m"});
    t.push_back({"cameras", std::to_string(a.cameras), "cameras", double(a.cameras), 0, a.mode});
    sight_tiles(r.j, t);
    reconstruction_tiles(r.j, t);
    return t;
  }

  Figures figures(const Page& page, const Result& r) const override {
    const AuditSummary& a = r.as<AuditSummary>();
    Figures f;
    f.coverage = a.coverage;
    f.gsd_p95_cm = a.gsd_p95_cm;
    f.big_holes = double(big_holes(a, page.options().hole_area_m2));
    f.unsafe_legs = double(a.unsafe_legs);
    return f;
  }

  std::string body(Page& page, const Result& r) const override {
    const json& j = r.j;
    std::ostringstream o;
    // References, not copies: the waypoints of a long plan are most of the document.
    const AuditSummary& a = r.as<AuditSummary>();
    const std::vector<AuditWaypointRecord>& wps = a.waypoints;
    const std::size_t listed = std::min(wps.size(), kMaxListedWaypoints);
    const auto area = [](const std::optional<double>& v) { return v.value_or(NAN); };
    // Map markers: waypoints (numbers), holes (H1 = largest), unsafe legs.
    std::vector<MapMark> marks;
    for (std::size_t i = 0; i < listed; ++i) {
      const Vec3& p = wps[i].position;
      marks.push_back({p.x(),
                       p.y(),
                       std::to_string(i + 1),
                       "waypoint",
                       fmt::format("waypoint {}", i + 1),
                       {fmt::format("x {}, y {}, z {} m", fixed(p.x(), 1), fixed(p.y(), 1), fixed(p.z(), 1)),
                        "height: " + wps[i].altitude_reference,
                        fmt::format("seen {} m², unique {} m²", fixed(area(wps[i].seen_area_m2), 0),
                                    fixed(area(wps[i].unique_area_m2), 0))}});
    }
    std::vector<Vec3> wp_xyz;
    for (const auto& w : wps) wp_xyz.push_back(w.position);
    const Result* fill = page.sibling(r, ResultKind::kFillGaps);
    const std::vector<Vec3> added = fill ? page.added_waypoints(*fill) : std::vector<Vec3>{};
    std::vector<std::vector<Cell>> hole_rows;
    for (std::size_t k = 0; k < a.holes.size(); ++k) {
      const double x = a.holes[k].centroid.x(), y = a.holes[k].centroid.y();
      const coverage::HoleRemedy remedy = coverage::hole_remedy(a.holes[k].centroid, wp_xyz, added);
      std::string suggestion = "–";
      if (remedy.added) {
        const Vec3& at = added[remedy.added->index];
        suggestion = remedy.aimed ? fmt::format("({:.1f}, {:.1f}, {:.1f}), {:.0f} m away", at.x(), at.y(), at.z(),
                                                remedy.added->distance_m)
                                  : "none nearer than waypoint " + std::to_string(remedy.waypoint->index + 1);
      }
      const bool near = remedy.waypoint.has_value();
      const std::size_t wp = near ? remedy.waypoint->index : 0;
      const double dist = near ? remedy.waypoint->distance_m : NAN;
      const double hole_m2 = a.holes[k].area_m2;
      marks.push_back({x,
                       y,
                       "H" + std::to_string(k + 1),
                       "hole",
                       fmt::format("hole {} (rank by area)", k + 1),
                       {fmt::format("area {} m²", fixed(hole_m2, 0)), fmt::format("centroid {:.1f}, {:.1f}", x, y),
                        near ? fmt::format("nearest waypoint {} at {:.0f} m", wp + 1, dist) : ""}});
      hole_rows.push_back({Cell::number(double(k + 1), 0), Cell::number(hole_m2, 0, "m²"),
                           Cell::text(fmt::format("{:.1f}, {:.1f}", x, y)),
                           near ? Cell::number(double(wp + 1), 0) : Cell::text("–"),
                           near ? Cell::number(dist, 0, "m") : Cell::text("–"), Cell::text(suggestion)});
    }
    std::vector<std::vector<Cell>> leg_rows;
    for (const AuditLegRecord& l : a.leg_records) {
      if (!l.unsafe) continue;
      const double x = l.at.x(), y = l.at.y(), z = l.at.z();
      const std::size_t from = l.from + 1, to = l.to + 1;
      marks.push_back(
          {x,
           y,
           "!",
           "unsafe",
           fmt::format("unsafe leg {} → {}", from, to),
           {fmt::format("clearance {} m", fixed(l.min_clearance_m, 1)), l.intersects ? "passes through a surface" : ""}});
      leg_rows.push_back({Cell::number(double(from), 0), Cell::number(double(to), 0), Cell::number(l.min_clearance_m, 2, "m"),
                          Cell::text(fmt::format("{}, {}, {}", fixed(x, 1), fixed(y, 1), fixed(z, 1))),
                          Cell::text(l.intersects ? "yes" : "no")});
    }
    o << "<div class=\"maps-row\">";  // side by side where the page is wide enough, as optimize's before/after
    const bool flown = std::filesystem::is_regular_file(r.dir / "coverage_planned.png");
    // The cross is explained only where the map shows one.
    const std::size_t missing = a.missing_photos.value_or(0);
    const std::string flown_caption = missing > 0
                                          ? fmt::format("flown: how many photos see each cell (✗ {} planned photo{} not taken)",
                                                        missing, missing == 1 ? "" : "s")
                                          : "flown: how many photos see each cell (every planned photo taken)";
    o << page.map(r, "coverage.png", marks, flown ? flown_caption : "coverage: how many cameras see each cell");
    // Planned vs flown: the plan's own map beside the photos', the missing photos crossed on both.
    if (flown) o << page.map(r, "coverage_planned.png", {}, "planned: how many of the plan's cameras would see each cell");
    o << "</div>";
    // Plots: multiplicity, best GSD, per waypoint.
    o << "<div class=\"plots\">";
    if (!a.multiplicity_histogram_m2.empty()) {
      std::vector<SvgBar> bars;
      const std::vector<double>& mh = a.multiplicity_histogram_m2;
      for (std::size_t k = 0; k < mh.size(); ++k)
        bars.push_back(
            {std::to_string(k), mh[k], -1.0, k == 0, fmt::format("seen by {} camera{}: {:.0f} m²", k, k == 1 ? "" : "s", mh[k])});
      SvgChart c;
      c.title = "Area by number of cameras that see it (red: never seen)";
      c.x_label = "cameras";
      c.y_label = "m²";
      c.value_format = "{:.0f}";
      c.width_px = 480;
      o << "<div class=\"plot\" data-plot=\"multiplicity\">" << svg_bar_chart(bars, c) << "</div>";
    }
    o << histogram_plot(j.value("gsd_histogram_cm", json()), "gsd", "cm", "Best GSD of each seen cell",
                        "best GSD, cm (lower edge of each bin)", 480);
    o << "</div>";
    std::vector<WaypointArea> bars;
    for (const auto& w : wps) bars.push_back({w.index + 1, area(w.seen_area_m2), area(w.unique_area_m2)});
    o << page.per_waypoint_chart(bars, "waypoints");
    o << "<h4>Holes, largest first (" << a.hole_count << " in all)</h4>";
    if (hole_rows.empty()) o << "<p>none</p>";
    else
      o << table_html({"hole", "area", "centroid x, y", "nearest waypoint", "distance",
                       fill ? "add a waypoint at (fill-gaps)" : "add a waypoint at (run plan fill-gaps)"},
                      hole_rows, "sortable holes");
    if (a.legs > 0) {
      o << "<h4>Unsafe legs (closer than " << fixed(a.clearance_m, 1) << " m to a surface)</h4>";
      if (leg_rows.empty()) o << "<p>none of " << a.legs << " legs</p>";
      else o << table_html({"from", "to", "clearance", "closest at x, y, z", "through a surface"}, leg_rows, "sortable legs");
    }
    o << sight_html(j);
    o << reconstruction_html(page, r);
    std::vector<std::vector<Cell>> wp_rows;
    for (std::size_t i = 0; i < listed; ++i) {
      const auto& w = wps[i];
      wp_rows.push_back({Cell::number(double(i + 1), 0), Cell::number(w.position.x(), 1), Cell::number(w.position.y(), 1),
                         Cell::number(w.position.z(), 1), Cell::number(area(w.seen_area_m2), 0, "m²"),
                         Cell::number(area(w.unique_area_m2), 0, "m²"), Cell::text(w.altitude_reference)});
    }
    const auto total = r.listed_of.find("waypoints");
    if (total != r.listed_of.end() && total->second > listed)
      o << "<p>The map, the chart and the table show the first " << listed << " of " << total->second
        << " waypoints; coverage.json holds every one.</p>";
    if (!wp_rows.empty())
      o << "<h4>Waypoints (click a heading to sort)</h4>"
        << table_html({"#", "x", "y", "z", "seen", "unique", "height"}, wp_rows, "sortable waypoints");
    o << page.parameters_and_inputs(j, {"resolution_m", "samples", "cameras", "mode", "along_track_step_m", "clearance_m",
                                        "triangles", "crs", "threads", "seconds", "rays_cast", "camera", "grid"});
    // Keys this page does not know yet (added by later versions) are still shown.
    static const std::vector<std::string> known = {"coverage",
                                                   "covered_area_m2",
                                                   "target_area_m2",
                                                   "uncovered_area_m2",
                                                   "samples",
                                                   "covered_samples",
                                                   "resolution_m",
                                                   "grid",
                                                   "cameras",
                                                   "mode",
                                                   "along_track_step_m",
                                                   "rays_cast",
                                                   "footprint_pairs",
                                                   "cameras_below_surface",
                                                   "multiplicity_histogram",
                                                   "gsd_cm",
                                                   "gsd_histogram_cm",
                                                   "camera",
                                                   "waypoints",
                                                   "holes",
                                                   "hole_count",
                                                   "legs",
                                                   "clearance_m",
                                                   "unsafe_legs",
                                                   "crs",
                                                   "geographic_bounds",
                                                   "triangles",
                                                   "inputs",
                                                   "warnings",
                                                   "threads",
                                                   "seconds",
                                                   "trace_seconds",
                                                   "line_of_sight",
                                                   "rth"};
    json more = json::object();
    for (auto it = j.begin(); it != j.end(); ++it)
      if (std::find(known.begin(), known.end(), it.key()) == known.end()) more[it.key()] = it.value();
    if (!more.empty()) o << "<h4>More in coverage.json</h4>" << parameters_html(more);
    return o.str();
  }
};

}  // namespace

const Section& audit_section() {
  static const AuditSection section;
  return section;
}

}  // namespace vantage::report::detail
