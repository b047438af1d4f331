#pragma once
// Reading numbers back out of a vantage HTML report (report/html_report.hpp): the sections,
// plots and tiles carry data attributes that these helpers find.
#include <cmath>
#include <regex>
#include <string>
#include <vector>

namespace vantage::testing {

/// The HTML of the section showing `file` (relative to the report folder); "" when absent.
inline std::string html_section(const std::string& html, const std::string& file) {
  const auto start = html.find("data-file=\"" + file + "\"");
  if (start == std::string::npos) return "";
  return html.substr(start, html.find("</section>", start) - start);
}

/// The SVG of plot `id` (data-plot), up to its end; "" when absent.
inline std::string html_plot(const std::string& html, const std::string& id) {
  const auto start = html.find("data-plot=\"" + id + "\"");
  if (start == std::string::npos) return "";
  return html.substr(start, html.find("</svg>", start) - start);
}

/// The value of the tile with data-key `key` (a regex: escape dots); NaN when absent.
inline double html_tile(const std::string& html, const std::string& key) {
  std::smatch m;
  if (!std::regex_search(html, m, std::regex("data-key=\"" + key + "\" data-value=\"([^\"]+)\""))) return NAN;
  return std::stod(m[1]);
}

/// The first group of every match of `pattern` in `text`.
inline std::vector<std::string> all_matches(const std::string& text, const std::string& pattern) {
  std::vector<std::string> out;
  const std::regex re(pattern);
  for (auto it = std::sregex_iterator(text.begin(), text.end(), re); it != std::sregex_iterator(); ++it)
    out.push_back((*it)[1]);
  return out;
}

/// How often `what` occurs in `text` (not overlapping).
inline std::size_t count_of(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (std::size_t p = 0; (p = text.find(what, p)) != std::string::npos; p += what.size()) ++n;
  return n;
}

}  // namespace vantage::testing
