// The HTML report's section of fill-gaps (fill_gaps.json): the waypoints added to reach the target.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <sstream>

#include "report_page.hpp"
#include "vantage/report/svg_plot.hpp"

namespace vantage::report::detail {

namespace {

class FillGapsSection final : public Section {
 public:
  Verdict verdict(const Page& page, const Result& r) const override {
    const FillGapsRecord& f = r.as<FillGapsRecord>();
    std::vector<std::string> parts;
    bool ok = true;
    coverage_part(f.coverage, page.target_for(r), parts, ok);
    parts.push_back(fmt::format("{} waypoints added to {}", f.added, f.count_before));
    return verdict_of(ok, parts);
  }

  std::vector<Tile> tiles(const Page& page, const Result& r) const override {
    const FillGapsRecord& f = r.as<FillGapsRecord>();
    std::vector<Tile> t;
    t.push_back(coverage_tile("coverage", f.coverage, "coverage", page.target_for(r)));
    t.push_back({"coverage before", percent(f.coverage_before), "coverage_before", f.coverage_before, 0, ""});
    t.push_back(
        {"waypoints added", std::to_string(f.added), "added", double(f.added), 0, "to " + std::to_string(f.count_before)});
    t.push_back({"route", fixed(f.route_length_m, 0) + " m", "route_length_m", f.route_length_m, 0,
                 "before " + fixed(f.route_length_before_m, 0) + " m"});
    return t;
  }

  Figures figures(const Page&, const Result& r) const override {
    Figures f;
    f.coverage = r.as<FillGapsRecord>().coverage;
    return f;
  }

  double own_target(const Result& r) const override { return r.as<FillGapsRecord>().target_coverage; }

  std::string body(Page& page, const Result& r) const override {
    const json& j = r.j;
    std::ostringstream o;
    o << page.map(r, "coverage.png", {}, "coverage with the added waypoints");
    const auto added = page.added_waypoints(r);
    std::vector<std::vector<Cell>> rows;
    const std::vector<std::size_t>& at = r.as<FillGapsRecord>().inserted_at;
    for (std::size_t k = 0; k < added.size(); ++k)
      rows.push_back({Cell::number(k < at.size() ? double(at[k] + 1) : NAN, 0), Cell::number(added[k].x(), 1),
                      Cell::number(added[k].y(), 1), Cell::number(added[k].z(), 1)});
    o << "<h4>Add these waypoints (number = position in the new route)</h4>"
      << (rows.empty() ? std::string("<p>none</p>") : table_html({"#", "x", "y", "z"}, rows, "sortable added"));
    o << page.file_links(r, {"waypoints.csv", "fill_gaps.json"});
    json params = j;
    params.erase("inputs");
    params.erase("inserted_at");
    o << "<h4>Parameters and figures</h4>" << parameters_html(params);
    o << page.inputs(j.value("inputs", json::array()));
    return o.str();
  }
};

}  // namespace

const Section& fill_gaps_section() {
  static const FillGapsSection section;
  return section;
}

}  // namespace vantage::report::detail
