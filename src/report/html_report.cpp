#include "vantage/report/html_report.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <vector>

#include "json_file.hpp"
#include "report_page.hpp"
#include "vantage/core/error.hpp"
#include "vantage/io/atomic_file.hpp"
#include "viewer_js.hpp"

namespace vantage::report {

void HtmlReportOptions::validate() const {
  if (target_coverage && !(*target_coverage > 0.0 && *target_coverage <= 1.0))
    throw_usage_error("`target_coverage` must be in (0, 1]");
  if (!(hole_area_m2 >= 0.0) || !std::isfinite(hole_area_m2)) throw_usage_error("`hole_area_m2` must be a finite area ≥ 0 m²");
}

namespace detail {

namespace {

// A leg of coverage.json the page shows: unsafe (or not saying it is safe), or with line-of-sight
// figures. The others are only counted.
bool leg_shown(const json& leg) {
  if (!leg.is_object() || leg.contains("los_share") || leg.contains("fresnel_share")) return true;
  const auto unsafe = leg.find("unsafe");
  return unsafe == leg.end() || !unsafe->is_boolean() || unsafe->get<bool>();
}

// coverage.json as the page needs it: the per-waypoint and per-camera arrays cut to their first
// kMaxListedWaypoints entries and the legs to those it shows (leg_shown) while parsing (the
// others are discarded as they are read), so the page's memory does not grow with the plan;
// `sizes` gets each cut array's full length. (Discarding also keeps the parse linear: nlohmann's
// callback parser scans the parent array at the end of every object it keeps.)
json read_coverage_for_page(const std::string& path, std::map<std::string, std::size_t>& sizes) {
  std::ifstream in(path);
  if (!in) throw_io_error(path, "cannot open");
  std::string key;  // the top-level key last seen
  bool counting = false, legs = false;
  std::size_t count = 0;
  const json::parser_callback_t cut = [&](int depth, json::parse_event_t event, json& parsed) {
    using E = json::parse_event_t;
    if (depth == 1 && event == E::key) key = parsed.get<std::string>();
    if (depth == 1 && event == E::array_start)
      counting = key == "waypoints" || key == "camera_positions" || key == "camera_poses", legs = key == "legs", count = 0;
    if (depth == 1 && event == E::array_end && (counting || legs)) counting = legs = false, sizes[key] = count;
    if ((counting || legs) && depth == 2 && (event == E::object_end || event == E::array_end || event == E::value)) {
      ++count;
      return counting ? count <= kMaxListedWaypoints : leg_shown(parsed);
    }
    return true;
  };
  try {
    return json::parse(in, cut);
  } catch (const json::parse_error&) {
    throw_input_error(path, 0, "malformed JSON");
  }
}

// The folder's key figures, each the worst over its results (named under the value).
std::vector<Tile> summary_tiles(const Page& page, const std::vector<Result>& results) {
  std::vector<Tile> t;
  const auto problems = std::count_if(results.begin(), results.end(), [](const Result& r) { return r.verdict.state < 0; });
  t.push_back({"results", std::to_string(results.size()), "summary.results", double(results.size()), problems ? -1 : 1,
               fmt::format("{} need attention", problems)});
  const Result* low = nullptr;
  double low_c = INFINITY;
  const Result* worst = nullptr;
  double worst_gsd = -INFINITY, unsafe = 0.0, big_holes = 0.0, least_clearance = INFINITY, required_clearance = NAN;
  const Result* tight = nullptr;
  for (const auto& r : results) {
    const Figures f = section_of(r.kind).figures(page, r);
    if (std::isfinite(f.coverage) && f.coverage < low_c) low_c = f.coverage, low = &r;
    if (std::isfinite(f.gsd_p95_cm) && f.gsd_p95_cm > worst_gsd) worst_gsd = f.gsd_p95_cm, worst = &r;
    big_holes += f.big_holes;
    if (std::isfinite(f.unsafe_legs)) unsafe += f.unsafe_legs;
    if (f.min_clearance_m < least_clearance) least_clearance = f.min_clearance_m, required_clearance = f.clearance_m, tight = &r;
  }
  auto where = [](const Result* r) { return r ? r->rel + " (" + r->label() + ")" : std::string(); };
  if (low)
    t.push_back({"lowest coverage", percent(low_c), "summary.lowest_coverage", low_c, low_c >= page.target_for(*low) ? 1 : -1,
                 where(low)});
  if (worst)
    t.push_back({"worst GSD (p95)", fixed(worst_gsd, 2) + " cm", "summary.worst_gsd_p95_cm", worst_gsd, 0, where(worst)});
  const double hole_m2 = page.options().hole_area_m2;
  t.push_back({"unsafe legs", fixed(unsafe, 0), "summary.unsafe_legs", unsafe, unsafe > 0 ? -1 : 1, "audits and tours"});
  t.push_back({"holes ≥ " + fixed(hole_m2, 0) + " m²", fixed(big_holes, 0), "summary.big_holes", big_holes,
               big_holes > 0 ? -1 : 1, "of the 10 largest per audit"});
  if (tight)
    t.push_back({"least clearance", fixed(least_clearance, 2) + " m", "summary.least_clearance_m", least_clearance,
                 least_clearance >= required_clearance ? 1 : -1, where(tight)});
  return t;
}

const char* kStyle =
    "body{font-family:system-ui,sans-serif;margin:0 auto;padding:1em 2em;max-width:1500px;color:#222}"
    "h1{margin:.2em 0}h2{border-bottom:2px solid #ccc;margin-top:2em;padding-bottom:.2em}h4{margin:1.2em 0 .4em}"
    ".verdicts{list-style:none;padding:0}.verdicts li{padding:3px 6px;margin:2px 0;border-left:6px solid #bbb}"
    ".verdicts li.good{border-color:#2ca02c}.verdicts li.bad{border-color:#d62728;background:#fff3f3}"
    ".badge{display:inline-block;min-width:4.5em;font-weight:bold}.good .badge{color:#1a7f1a}.bad .badge{color:#c01010}"
    ".tiles{display:flex;flex-wrap:wrap;gap:10px;margin:.6em 0}.tile{border:1px solid #ddd;border-radius:6px;padding:8px 12px;"
    "min-width:120px;background:#fafafa}.tile.good{border-color:#9fd49f;background:#f3fbf3}.tile.bad{border-color:#f0a0a0;"
    "background:#fff3f3}.tile-label{font-size:12px;color:#666}.tile-value{font-size:22px;font-weight:600}"
    ".tile-note{font-size:11px;color:#777}"
    "table{border-collapse:collapse;margin:.3em 0;font-size:13px}th,td{padding:2px 10px;text-align:left;border-bottom:1px solid "
    "#eee}"
    "td.num{text-align:right;font-variant-numeric:tabular-nums}table.sortable th{cursor:pointer;user-select:none}"
    "table.sortable th[data-sort=asc]::after{content:' \\25B2'}table.sortable th[data-sort=desc]::after{content:' \\25BC'}"
    "table.params td:first-child{color:#555}code{font-size:11px}"
    ".map-block{display:flex;gap:14px;margin:.6em 0;align-items:flex-start}.map-col{flex:1;min-width:0}"
    ".maps-row{display:flex;gap:10px;flex-wrap:wrap}.maps-row .map-block{flex:1 1 "
    "560px;flex-direction:column;align-items:stretch}"
    ".maps-row .map-legend{width:auto}"
    ".map-viewer{position:relative;height:600px;border:1px solid #bbb;background:#ececec;overflow:hidden}"
    ".view3d-frame{display:block;width:100%;height:min(75vh,640px);border:1px solid #bbb;background:#f4f4f4}"
    ".mv-view{position:absolute;inset:0;cursor:grab;overflow:hidden}.mv-dragging{cursor:grabbing}"
    ".mv-inner{position:absolute;left:0;top:0;overflow:hidden;transform-origin:0 0}.mv-inner img{position:absolute;"
    "max-width:none}.mv-layer{position:absolute;inset:0;pointer-events:none}"
    ".mv-marker{position:absolute;transform:translate(-50%,-50%);pointer-events:auto;font:bold 11px sans-serif;"
    "padding:1px 4px;border-radius:9px;border:1px solid #000;background:#fff;cursor:pointer}"
    ".mv-crowded .mv-waypoint,.mv-crowded .mv-added{font-size:0;padding:3px;min-width:0}"
    ".mv-hole{background:#ffe0f0;border-color:#b0007a}.mv-added{background:#fff2b3;border-color:#a06000}.mv-unsafe{background:#"
    "d62728;color:#fff}"
    ".mv-popup{position:absolute;background:#fff;border:1px solid #888;padding:6px 8px;font-size:12px;"
    "box-shadow:0 2px 6px rgba(0,0,0,.3);z-index:5;max-width:320px}"
    ".mv-toolbar{display:flex;gap:6px;align-items:center;margin-bottom:3px}.mv-caption{font-weight:600;margin-right:auto}"
    ".mv-tools{display:flex;gap:4px;align-items:center}.mv-readout{font-size:12px;color:#555;min-width:12em}"
    ".map-legend{width:290px;font-size:13px}.legend-title{font-size:12px;color:#444;margin-bottom:6px}"
    ".legend-row{display:flex;align-items:center;gap:6px;margin:2px 0}.legend-heading{font-weight:600;margin-top:8px}"
    ".swatch{display:inline-block;flex:none}.swatch canvas{display:block}.legend-value{margin-left:auto;color:#555}"
    ".legend-help{font-size:11px;color:#777;margin-top:10px}.plain-image img{max-width:100%;border:1px solid #ddd}"
    ".plots{display:flex;flex-wrap:wrap;gap:12px}.plot svg{background:#fff;border:1px solid #eee}"
    ".files{font-size:13px}.warnings{background:#fff8e0;border-left:6px solid #e6a700;padding:4px 4px 4px 24px}";

std::string page_html(Page& page, std::vector<Result>& results) {
  const HtmlReportOptions& options = page.options();
  for (auto& r : results) r.verdict = section_of(r.kind).verdict(page, r);
  std::ostringstream o;
  o << "<!doctype html><html lang=\"en\"><head><meta charset=\"utf-8\"><title>" << h(options.title)
    << "</title><meta name=\"viewport\" content=\"width=device-width\"><style>" << kStyle << "</style></head><body>\n<h1>"
    << h(options.title) << "</h1>\n";
  // Summary first: the verdict line, the folder's worst figures, one verdict per result.
  const auto bad = std::count_if(results.begin(), results.end(), [](const Result& r) { return r.verdict.state < 0; });
  o << "<section id=\"summary\"><p class=\"verdict-line\" data-results=\"" << results.size() << "\" data-problems=\"" << bad
    << "\"><b>"
    << (bad == 0 ? "All results pass their checks" : fmt::format("{} of {} results need attention", bad, results.size()))
    << "</b> (coverage against target, worst GSD, unsafe legs, holes ≥ " << fixed(options.hole_area_m2, 0) << " m²).</p>";
  o << tiles_html(summary_tiles(page, results));
  o << "<ul class=\"verdicts\">";
  for (const auto& r : results)
    o << "<li class=\""
      << (r.verdict.state > 0   ? "good"
          : r.verdict.state < 0 ? "bad"
                                : "")
      << "\"><span class=\"badge\">"
      << (r.verdict.state > 0   ? "OK"
          : r.verdict.state < 0 ? "CHECK"
                                : "INFO")
      << "</span> <a href=\"#" << h(r.anchor) << "\">" << h(r.rel) << " — " << r.label() << "</a>: " << h(r.verdict.text)
      << "</li>";
  o << "</ul>";
  o << "</section>\n";
  for (const auto& r : results) {
    o << "<section class=\"result\" id=\"" << h(r.anchor) << "\" data-kind=\"" << r.label() << "\" data-file=\""
      << h(fs::relative(r.file, page.root()).generic_string()) << "\"><h2>" << h(r.rel) << " — " << r.label() << "</h2>";
    o << "<p class=\"verdict "
      << (r.verdict.state > 0   ? "good"
          : r.verdict.state < 0 ? "bad"
                                : "")
      << "\"><b>"
      << (r.verdict.state > 0   ? "OK"
          : r.verdict.state < 0 ? "CHECK"
                                : "INFO")
      << "</b> " << h(r.verdict.text) << "</p>";
    o << tiles_html(section_of(r.kind).tiles(page, r));
    if (r.j.contains("warnings") && r.j["warnings"].is_array() && !r.j["warnings"].empty()) {
      o << "<ul class=\"warnings\">";
      for (const auto& w : r.j["warnings"]) o << "<li>" << h(w.is_string() ? w.get<std::string>() : w.dump()) << "</li>";
      o << "</ul>";
    }
    if (fs::is_regular_file(r.dir / "view3d.html")) o << view3d_html(page.assets(), r.dir / "view3d.html");
    o << section_of(r.kind).body(page, r);
    o << "</section>\n";
  }
  std::string js = kViewerJs;
  for (std::size_t p = 0; (p = js.find("</", p)) != std::string::npos; p += 3) js.replace(p, 2, "<\\/");
  o << "<script>" << js << "</script>\n</body></html>\n";
  return o.str();
}

}  // namespace

}  // namespace detail

using detail::Page;
using detail::Result;
using detail::ResultKind;
namespace fs = std::filesystem;

std::size_t write_html_report(const std::string& dir, const HtmlReportOptions& options) {
  options.validate();
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) throw_io_error(dir, "no such directory");
  std::vector<Result> results;
  for (const auto& e : fs::recursive_directory_iterator(dir)) {
    const auto name = e.path().filename().string();
    // Staging folders of a command still running are not results yet.
    // (Below `dir` only: a command writes its own report over its staging folder.)
    if (fs::relative(e.path(), dir, ec).generic_string().find(".staging-") != std::string::npos) continue;
    const auto kind = e.is_regular_file() ? detail::result_kind(name) : std::nullopt;
    if (!kind) continue;
    Result r;
    r.file = e.path();
    r.kind = *kind;
    r.dir = e.path().parent_path();
    r.rel = fs::relative(r.dir, dir).generic_string();
    // A result in DIR itself is named after the folder, not ".".
    if (r.rel == ".") r.rel = fs::absolute(r.dir, ec).lexically_normal().filename().string();
    if (r.rel.empty()) r.rel = fs::absolute(r.dir, ec).lexically_normal().parent_path().filename().string();
    results.push_back(std::move(r));
  }
  if (results.empty()) throw_input_error(dir, 0, "no " + detail::result_file_list() + " under it");
  std::sort(results.begin(), results.end(),
            [](const Result& a, const Result& b) { return a.dir != b.dir ? a.dir < b.dir : a.kind < b.kind; });
  for (std::size_t k = 0; k < results.size(); ++k) {
    results[k].j = results[k].kind == ResultKind::kAudit
                       ? detail::read_coverage_for_page(results[k].file.string(), results[k].listed_of)
                       : detail::read_json_file(results[k].file.string());
    if (!results[k].j.is_object()) throw_input_error(results[k].file.string(), 0, "not a JSON object");
    results[k].record = detail::record_from_json(results[k].kind, results[k].j, results[k].file.string());
    // The page's coverage.json holds only the legs it shows; the audit has as many as were counted.
    if (const auto legs = results[k].listed_of.find("legs"); legs != results[k].listed_of.end())
      std::get<AuditSummary>(results[k].record).legs = legs->second;
    results[k].anchor = fmt::format("r{}", k + 1);
  }
  const fs::path page = options.out.empty() ? fs::path(dir) / "index.html" : fs::path(options.out);
  Page report(fs::path(dir), fs::absolute(page, ec), options, results);
  const std::string html = detail::page_html(report, results);
  if (page.has_parent_path()) io::ensure_directory(page.parent_path().string());
  io::write_file_atomically(page.string(), [&](std::ostream& out) { out << html; });
  return results.size();
}

std::size_t write_html_report(const std::string& dir, const std::string& title) {
  HtmlReportOptions options;
  options.title = title;
  return write_html_report(dir, options);
}

}  // namespace vantage::report
