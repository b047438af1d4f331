// The HTML report's section of the altitude optimization (optimize.json): the plans compared, heights per waypoint.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <sstream>

#include "report_page.hpp"
#include "vantage/report/svg_plot.hpp"

namespace vantage::report::detail {

namespace {

class OptimizeSection final : public Section {
 public:
  Verdict verdict(const Page& page, const Result& r) const override {
    const OptimizeSummary& o = r.as<OptimizeSummary>();
    std::vector<std::string> parts;
    bool ok = true;
    coverage_part(o.after.coverage, page.target_for(r), parts, ok);
    parts.push_back("status " + o.status);
    parts.push_back(fmt::format("mean GSD {} → {} cm", fixed(o.before.mean_gsd_cm, 2), fixed(o.after.mean_gsd_cm, 2)));
    if (o.after.constraint_violations > 0)
      ok = false, parts.push_back(fmt::format("{} constraint violations", o.after.constraint_violations));
    return verdict_of(ok, parts);
  }

  std::vector<Tile> tiles(const Page& page, const Result& r) const override {
    const OptimizeSummary& o = r.as<OptimizeSummary>();
    const PlanFigures &b = o.before, &a = o.after;
    std::vector<Tile> t;
    t.push_back(coverage_tile("coverage after", a.coverage, "after.coverage", page.target_for(r)));
    t.push_back({"coverage before", percent(b.coverage), "before.coverage", b.coverage, 0, ""});
    t.push_back({"mean GSD after", fixed(a.mean_gsd_cm, 2) + " cm", "after.mean_gsd_cm", a.mean_gsd_cm, 0,
                 "before " + fixed(b.mean_gsd_cm, 2) + " cm"});
    t.push_back({"mean height after", fixed(a.mean_height_above_surface_m, 1) + " m", "after.mean_height_above_surface_m",
                 a.mean_height_above_surface_m, 0, "before " + fixed(b.mean_height_above_surface_m, 1) + " m"});
    t.push_back({"status", o.status, "", 0.0, 0, std::to_string(o.evaluations) + " evaluations"});
    return t;
  }

  Figures figures(const Page&, const Result& r) const override {
    Figures f;
    f.coverage = r.as<OptimizeSummary>().after.coverage;
    return f;
  }

  double own_target(const Result& r) const override { return r.as<OptimizeSummary>().target_coverage.value_or(NAN); }

  std::string body(Page& page, const Result& r) const override {
    const json& j = r.j;
    std::ostringstream o;
    // Coverage against mean height for each plan the run evaluated.
    const OptimizeSummary& summary = r.as<OptimizeSummary>();
    std::vector<std::pair<std::string, PlanFigures>> plans = {{"before", summary.before}, {"after", summary.after}};
    plans.insert(plans.end(), summary.baselines.begin(), summary.baselines.end());
    std::vector<SvgSeries> series;
    for (const auto& [name, p] : plans)
      series.push_back({name,
                        {p.mean_height_above_surface_m},
                        {100.0 * p.coverage},
                        true,
                        false,
                        {fmt::format("{}: coverage {}, mean height {} m, mean GSD {} cm", name, percent(p.coverage),
                                     fixed(p.mean_height_above_surface_m, 1), fixed(p.mean_gsd_cm, 2))}});
    SvgChart c;
    c.title = "Coverage against mean height above the surface";
    c.x_label = "mean height above the surface, m";
    c.y_label = "coverage, %";
    c.width_px = 520;
    c.value_format = "{:.4g}";
    o << "<div class=\"plots\"><div class=\"plot\" data-plot=\"coverage-altitude\">" << svg_line_chart(series, c) << "</div>";
    // Heights per waypoint, before and after.
    const std::vector<OptimizeWaypointRow>& wps = summary.waypoints;
    if (!wps.empty()) {
      SvgSeries before{"before", {}, {}, true, true, {}}, after{"after", {}, {}, true, true, {}};
      for (std::size_t i = 0; i < wps.size(); ++i) {
        before.x.push_back(double(i + 1)), before.y.push_back(wps[i].height_before_m);
        after.x.push_back(double(i + 1)), after.y.push_back(wps[i].height_after_m);
      }
      SvgChart hc;
      hc.title = "Height above the surface per waypoint";
      hc.x_label = "waypoint";
      hc.y_label = "m";
      hc.width_px = 520;
      o << "<div class=\"plot\" data-plot=\"heights\">" << svg_line_chart({before, after}, hc) << "</div>";
    }
    o << "</div>";
    o << "<div class=\"maps-row\">" << page.map(r, "before.png", {}, "coverage before")
      << page.map(r, "after.png", {}, "coverage after") << "</div>";
    o << "<div class=\"maps-row\">" << page.map(r, "gsd_before.png", {}, "best GSD before")
      << page.map(r, "gsd_after.png", {}, "best GSD after") << "</div>";
    std::vector<std::vector<Cell>> rows;
    for (const auto& [name, p] : plans)
      rows.push_back({Cell::text(name),
                      {h(percent(p.coverage)), p.coverage},
                      Cell::number(p.mean_height_above_surface_m, 1, "m"),
                      Cell::number(p.mean_gsd_cm, 2, "cm"),
                      Cell::number(p.gsd_cm.p95, 2, "cm"),
                      Cell::number(p.gsd_ratio, 2),
                      Cell::number(double(p.constraint_violations), 0)});
    o << "<h4>Plans compared</h4>"
      << table_html({"plan", "coverage", "mean height", "mean GSD", "GSD p95", "worst/best GSD", "violations"}, rows,
                    "sortable plans");
    std::vector<std::vector<Cell>> wrows;
    for (std::size_t i = 0; i < wps.size(); ++i) {
      const OptimizeWaypointRow& w = wps[i];
      wrows.push_back({Cell::number(double(i + 1), 0), Cell::number(w.x, 1), Cell::number(w.y, 1), Cell::number(w.z_before, 1),
                       Cell::number(w.z_after, 1), Cell::number(w.height_after_m - w.height_before_m, 1, "m")});
    }
    if (!wrows.empty())
      o << "<h4>Waypoints</h4>" << table_html({"#", "x", "y", "z before", "z after", "change"}, wrows, "sortable waypoints");
    o << page.file_links(r, {"optimized.csv", "optimize.json"});
    o << "<h4>Parameters</h4>" << parameters_html(j.value("parameters", json::object()));
    o << page.inputs(j.value("inputs", json::array()));
    return o.str();
  }
};

}  // namespace

const Section& optimize_section() {
  static const OptimizeSection section;
  return section;
}

}  // namespace vantage::report::detail
