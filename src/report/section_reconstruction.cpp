// The HTML report's reconstructability part of an audit (coverage.json `reconstruction`).
#include "section_reconstruction.hpp"

#include <fmt/format.h>

#include <sstream>

namespace vantage::report::detail {

namespace {

// The share of the area at the target a crew can fly with: below it, holes in the model are expected.
constexpr double kGoodShare = 0.95;

const json* record(const json& j) {
  const auto it = j.find("reconstruction");
  return it != j.end() && it->is_object() ? &*it : nullptr;
}

double num(const json& j, const char* key) {
  const auto it = j.find(key);
  return it != j.end() && it->is_number() ? it->get<double>() : NAN;
}

std::size_t blocks_of(const json& rec) {
  const auto it = rec.find("block_cameras");
  return it != rec.end() && it->is_array() ? it->size() : 0;
}

// How much of the unseen area no flight could see (unreachable) and how much this plan missed.
std::string unseen_html(const json& rec) {
  const double unseen = num(rec, "unseen_area_m2"), unreachable = num(rec, "unreachable_area_m2"),
               missed = num(rec, "missed_area_m2");
  const auto it = rec.find("reachability");
  if (!std::isfinite(unseen) || it == rec.end() || !it->is_object()) return "";
  const json& q = *it;
  std::ostringstream o;
  o << "<p>Unseen: " << fixed(unseen, 0) << " m². ";
  if (!(unseen > 0)) return o.str() + "</p>";
  o << "<b>" << fixed(unreachable, 0) << " m² (" << fixed(100 * unreachable / unseen, 1) << " %) unreachable</b>: no viewpoint "
    << fixed(num(q, "zmin_m"), 0) << " m or more over the surface, within " << fixed(num(q, "dmax_m"), 0) << " m and "
    << fixed(num(q, "max_incidence_deg"), 0)
    << "° of the normal, has a clear line to it (under overhangs and bridges, in deep slots): no plan can fill it. "
    << fixed(missed, 0) << " m² (" << fixed(100 * missed / unseen, 1)
    << " %) missed: a camera could see it, this plan has none there (" << fixed(num(q, "rays"), 0)
    << " directions tested per sample; holes.geojson gives each hole's class).</p>";
  return o.str();
}

}  // namespace

void reconstruction_verdict(const json& j, std::vector<std::string>& parts, bool& ok) {
  const json* rec = record(j);
  if (!rec) return;
  const double share = num(*rec, "share_at_target");
  const std::size_t blocks = blocks_of(*rec);
  ok = ok && share >= kGoodShare && blocks <= 1;
  parts.push_back(fmt::format("reconstructable {} % at q ≥ {}, {} block{}", fixed(100 * share, 1), fixed(num(*rec, "target"), 2),
                              blocks, blocks == 1 ? "" : "s"));
}

void reconstruction_tiles(const json& j, std::vector<Tile>& t) {
  const json* rec = record(j);
  if (!rec) return;
  const double share = num(*rec, "share_at_target");
  t.push_back({"reconstructable", fixed(100 * share, 1) + " %", "reconstruction.share_at_target", share,
               share >= kGoodShare ? 1 : -1, "q ≥ " + fixed(num(*rec, "target"), 2)});
  t.push_back({"reconstructability p05", fixed(num(*rec, "p05"), 2), "reconstruction.p05", num(*rec, "p05"), 0,
               "mean " + fixed(num(*rec, "mean"), 2)});
  const std::size_t blocks = blocks_of(*rec);
  const std::size_t weak = rec->contains("weak_links") ? (*rec)["weak_links"].size() : 0;
  t.push_back({"predicted blocks", std::to_string(blocks), "reconstruction.blocks", double(blocks), blocks <= 1 ? 1 : -1,
               fmt::format("{} weak link{}", weak, weak == 1 ? "" : "s")});
}

std::string reconstruction_html(Page& page, const Result& r) {
  const json* rec = record(r.j);
  if (!rec) return "";
  std::ostringstream o;
  o << "<h4>Will it reconstruct?</h4>";
  o << "<p>Reconstructability q of each cell: Smith et al. 2018's sum over the pairs of views within d<sub>max</sub> = "
    << fixed(num(*rec, "dmax_m"), 0) << " m (" << h(rec->value("dmax_source", std::string())) << ") of parallax, range and "
    << "incidence terms. Median largest parallax " << fixed(num(*rec, "parallax_p50_deg"), 1) << "°. Blocks: the cameras "
    << "linked by enough co-seen area at a matchable parallax and scale; a weak link is one whose loss splits a block.</p>";
  o << unseen_html(*rec);
  // The cameras labelled by their block (B1 …), the weak links marked at their midpoints.
  std::vector<MapMark> marks;
  const json cams = r.j.value("camera_positions", json::array());
  const auto cam_xy = [&](std::size_t c, double& x, double& y) {
    if (c >= cams.size()) return false;
    x = num(cams[c], "x"), y = num(cams[c], "y");
    return std::isfinite(x) && std::isfinite(y);
  };
  std::vector<std::vector<Cell>> rows;
  const json blocks = rec->value("block_cameras", json::array());
  for (std::size_t b = 0; b < blocks.size(); ++b) {
    const std::string label = "B" + std::to_string(b + 1);
    for (const auto& c : blocks[b]) {
      double x = 0, y = 0;
      if (!c.is_number_unsigned() || !cam_xy(c.get<std::size_t>(), x, y)) continue;
      marks.push_back({x, y, label, "waypoint", fmt::format("camera {} in block {}", c.get<std::size_t>() + 1, b + 1), {}});
    }
    const std::string first = blocks[b].empty() ? "–" : std::to_string(blocks[b].front().get<std::size_t>() + 1);
    const std::string last = blocks[b].empty() ? "–" : std::to_string(blocks[b].back().get<std::size_t>() + 1);
    rows.push_back({Cell::text(label), Cell::number(double(blocks[b].size()), 0), Cell::text(first + " … " + last)});
  }
  for (const auto& w : rec->value("weak_links", json::array())) {
    double x0 = 0, y0 = 0, x1 = 0, y1 = 0;
    if (!w.is_array() || w.size() != 2 || !cam_xy(w[0].get<std::size_t>(), x0, y0) || !cam_xy(w[1].get<std::size_t>(), x1, y1))
      continue;
    marks.push_back({0.5 * (x0 + x1),
                     0.5 * (y0 + y1),
                     "!",
                     "unsafe",
                     fmt::format("weak link: cameras {} and {}", w[0].get<std::size_t>() + 1, w[1].get<std::size_t>() + 1),
                     {"its loss splits the block"}});
  }
  o << page.map(r, "reconstructability.png", marks, "reconstructability q of each cell (cameras labelled by block)");
  const json views = rec->value("views_histogram", json::object());
  if (views.is_object() && !views.empty()) {
    std::vector<SvgBar> bars;
    for (const auto& [k, v] : views.items())
      if (v.is_number())
        bars.push_back({k, 100 * v.get<double>(), -1.0, k == "0" || k == "1",
                        fmt::format("{} view{}: {:.1f} % of the area", k, k == "1" ? "" : "s", 100 * v.get<double>())});
    SvgChart c;
    c.title = "Area by views within dmax (Pix4D's classes; red: cannot be triangulated)";
    c.x_label = "views";
    c.y_label = "% of area";
    c.value_format = "{:.1f}";
    c.width_px = 480;
    o << "<div class=\"plots\"><div class=\"plot\" data-plot=\"recon-views\">" << svg_bar_chart(bars, c) << "</div></div>";
  }
  if (!rows.empty()) o << table_html({"block", "cameras", "cameras (first … last)"}, rows, "sortable blocks");
  return o.str();
}

}  // namespace vantage::report::detail
