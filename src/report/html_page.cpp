#include "html_page.hpp"

#include <fmt/format.h>

#include <cmath>
#include <fstream>
#include <sstream>

#include "vantage/core/error.hpp"
#include "vantage/report/svg_plot.hpp"

namespace vantage::report::detail {

double jnum(const json& j, const char* key) {
  if (!j.is_object() || !j.contains(key) || !j[key].is_number()) return NAN;
  return j[key].get<double>();
}

std::string jstr(const json& j, const char* key) {
  if (!j.is_object() || !j.contains(key) || !j[key].is_string()) return "";
  return j[key].get<std::string>();
}

std::string fixed(double v, int decimals) { return std::isfinite(v) ? fmt::format("{:.{}f}", v, decimals) : "–"; }
std::string percent(double fraction) { return std::isfinite(fraction) ? fmt::format("{:.2f} %", 100.0 * fraction) : "–"; }
std::string raw(double v) { return std::isfinite(v) ? fmt::format("{}", v) : "nan"; }

std::string base64(const std::string& bytes) {
  static const char* abc = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  std::size_t i = 0;
  for (; i + 2 < bytes.size(); i += 3) {
    const unsigned v = unsigned(static_cast<unsigned char>(bytes[i])) << 16 |
                       unsigned(static_cast<unsigned char>(bytes[i + 1])) << 8 | static_cast<unsigned char>(bytes[i + 2]);
    out += abc[v >> 18 & 63], out += abc[v >> 12 & 63], out += abc[v >> 6 & 63], out += abc[v & 63];
  }
  if (i < bytes.size()) {
    unsigned v = unsigned(static_cast<unsigned char>(bytes[i])) << 16;
    if (i + 1 < bytes.size()) v |= unsigned(static_cast<unsigned char>(bytes[i + 1])) << 8;
    out += abc[v >> 18 & 63], out += abc[v >> 12 & 63];
    out += i + 1 < bytes.size() ? abc[v >> 6 & 63] : '=';
    out += '=';
  }
  return out;
}

std::string tiles_html(const std::vector<Tile>& tiles) {
  std::ostringstream o;
  o << "<div class=\"tiles\">";
  for (const auto& t : tiles) {
    o << "<div class=\"tile" << (t.state > 0 ? " good" : t.state < 0 ? " bad" : "") << "\"";
    if (!t.key.empty()) o << " data-key=\"" << xml_escape(t.key) << "\" data-value=\"" << raw(t.value) << "\"";
    o << "><div class=\"tile-label\">" << xml_escape(t.label) << "</div><div class=\"tile-value\">" << xml_escape(t.text)
      << "</div>";
    if (!t.note.empty()) o << "<div class=\"tile-note\">" << xml_escape(t.note) << "</div>";
    o << "</div>";
  }
  o << "</div>\n";
  return o.str();
}

Cell Cell::text(const std::string& s) { return {xml_escape(s), NAN}; }
Cell Cell::number(double v, int decimals, const std::string& unit) {
  return {xml_escape(fixed(v, decimals) + (unit.empty() || !std::isfinite(v) ? "" : " " + unit)), v};
}

std::string table_html(const std::vector<std::string>& head, const std::vector<std::vector<Cell>>& rows, const std::string& cls,
                       const std::string& id) {
  std::ostringstream o;
  o << "<table class=\"" << cls << "\"" << (id.empty() ? "" : " id=\"" + xml_escape(id) + "\"") << "><thead><tr>";
  for (const auto& h : head) o << "<th>" << xml_escape(h) << "</th>";
  o << "</tr></thead><tbody>";
  for (const auto& r : rows) {
    o << "<tr>";
    for (const auto& c : r) {
      o << "<td";
      if (std::isfinite(c.sort)) o << " class=\"num\" data-v=\"" << raw(c.sort) << "\"";
      o << ">" << c.html << "</td>";
    }
    o << "</tr>";
  }
  o << "</tbody></table>\n";
  return o.str();
}

namespace {
void flatten(const json& j, const std::string& prefix, std::vector<std::vector<Cell>>& rows) {
  for (auto it = j.begin(); it != j.end(); ++it) {
    const std::string name = prefix.empty() ? it.key() : prefix + "." + it.key();
    const json& v = it.value();
    if (v.is_object()) {
      flatten(v, name, rows);
      continue;
    }
    std::string text;
    if (v.is_array()) {
      bool scalars = v.size() <= 16;
      for (const auto& e : v) scalars = scalars && !e.is_structured();
      if (!scalars) continue;  // lists of records have their own tables
      for (std::size_t k = 0; k < v.size(); ++k)
        text += (k ? ", " : "") + (v[k].is_string() ? v[k].get<std::string>() : v[k].dump());
    } else if (v.is_string()) {
      text = v.get<std::string>();
    } else if (v.is_null()) {
      text = "–";
    } else {
      text = v.dump();
    }
    rows.push_back({Cell::text(name), Cell::text(text)});
  }
}
}  // namespace

std::string parameters_html(const json& object) {
  std::vector<std::vector<Cell>> rows;
  if (object.is_object()) flatten(object, "", rows);
  return table_html({"parameter", "value"}, rows, "params");
}

std::string Assets::src(const fs::path& file) const {
  if (!single_) return xml_escape(fs::relative(file, page_dir_).generic_string());
  std::ifstream in(file, std::ios::binary);
  if (!in) throw_io_error(file.string(), "cannot open to embed it in the report");
  std::ostringstream bytes;
  bytes << in.rdbuf();
  return "data:image/png;base64," + base64(bytes.str());
}

std::string Assets::link(const fs::path& file, const std::string& text) const {
  if (single_) return "<span class=\"file\">" + xml_escape(text) + "</span>";
  return "<a href=\"" + xml_escape(fs::relative(file, page_dir_).generic_string()) + "\">" + xml_escape(text) + "</a>";
}

std::string view3d_html(const Assets& assets, const fs::path& view3d) {
  std::ostringstream o;
  o << "<div class=\"view3d\"><h3>3D view</h3><p>The surface coloured by the same scale as the map below, the cameras,"
       " the path and the holes: drag to turn, wheel to zoom, click a camera, H for the keys. "
    << assets.link(view3d, "view3d.html") << (assets.single_file() ? " is embedded here." : " opens it full page.") << "</p>";
  // Lazy: a folder of many results does not open a WebGL context per result at once.
  o << "<iframe class=\"view3d-frame\" title=\"3D view\" loading=\"lazy\" ";
  if (assets.single_file()) {
    std::ifstream in(view3d, std::ios::binary);
    if (!in) throw_io_error(view3d.string(), "cannot open to embed it in the report");
    std::ostringstream page;
    page << in.rdbuf();
    o << "srcdoc=\"" << xml_escape(page.str()) << "\"";
  } else {
    o << "src=\"" << xml_escape(fs::relative(view3d, assets.page_dir()).generic_string()) << "\"";
  }
  o << "></iframe></div>";
  return o.str();
}

std::string map_viewer_html(const Assets& assets, const fs::path& png, const json& sidecar, const std::vector<MapMark>& marks,
                            const std::string& id, const std::string& caption) {
  const std::string src = assets.src(png);
  json spec;
  if (sidecar.is_object() && sidecar.contains("map_px") && sidecar.contains("extent")) {
    spec["map_px"] = sidecar["map_px"];
    spec["extent"] = sidecar["extent"];
  }
  json ms = json::array();
  for (const auto& m : marks)
    ms.push_back({{"x", m.x}, {"y", m.y}, {"label", m.label}, {"kind", m.kind}, {"title", m.title}, {"info", m.info}});
  spec["markers"] = ms;
  std::string spec_text = spec.dump();
  // The JSON sits in a <script> element: "</" would end it early.
  for (std::size_t p = 0; (p = spec_text.find("</", p)) != std::string::npos; p += 3) spec_text.replace(p, 2, "<\\/");
  std::ostringstream o;
  o << "<figure class=\"map-block\" data-map=\"" << xml_escape(id) << "\"><div class=\"map-col\"><div class=\"mv-toolbar\">"
    << "<span class=\"mv-caption\">" << xml_escape(caption) << "</span></div>";
  if (spec.contains("map_px")) {
    o << "<div class=\"map-viewer\" id=\"" << xml_escape(id) << "\"><img class=\"map-image\" alt=\"" << xml_escape(caption)
      << "\" src=\"" << src << "\"><script type=\"application/json\">" << spec_text << "</script></div>";
  } else {
    // No sidecar (an older result, a GSD map): the image as it is, scaled to the column.
    o << "<div class=\"plain-image\"><img class=\"map-image\" alt=\"" << xml_escape(caption) << "\" src=\"" << src << "\"></div>";
  }
  o << "</div>";
  if (sidecar.is_object() && sidecar.contains("legend")) {
    o << "<div class=\"map-legend\">";
    if (const std::string t = jstr(sidecar, "title"); !t.empty())
      o << "<div class=\"legend-title\">" << xml_escape(t) << "</div>";
    for (const auto& row : sidecar["legend"]) {
      const bool heading = row.value("heading", false);
      const std::string text = row.value("text", std::string()), value = row.value("value", std::string());
      o << "<div class=\"legend-row" << (heading ? " legend-heading" : "") << "\">";
      if (row.contains("swatch_px") && row["swatch_px"].is_array() && row["swatch_px"].size() == 4) {
        const auto& s = row["swatch_px"];
        // The swatch is cut out of the PNG itself by the viewer script (drawn by the same code as the map).
        o << "<span class=\"swatch\" style=\"width:" << s[2].get<int>() << "px;height:" << s[3].get<int>() << "px\" data-px=\""
          << s[0].get<int>() << ',' << s[1].get<int>() << ',' << s[2].get<int>() << ',' << s[3].get<int>() << "\"></span>";
      }
      o << "<span class=\"legend-text\">" << xml_escape(text) << "</span>";
      if (!value.empty()) o << "<span class=\"legend-value\">" << xml_escape(value) << "</span>";
      o << "</div>";
    }
    o << "<div class=\"legend-help\">wheel or +/− to zoom, drag to pan, double-click to fit; click a marker for its "
         "numbers</div>";
    o << "</div>";
  }
  o << "</figure>\n";
  return o.str();
}

}  // namespace vantage::report::detail
