#pragma once
// Private: the building blocks of the HTML report (html_report.cpp): reading numbers out of the
// result files without a schema, tiles, tables, map viewers, image sources (relative or data URI).
#include <nlohmann/json.hpp>

#include <filesystem>
#include <map>
#include <string>
#include <vector>

namespace vantage::report::detail {

namespace fs = std::filesystem;
using nlohmann::json;

/// j[key] as a number; NaN when absent, null or not a number.
double jnum(const json& j, const char* key);
/// j[key] as a string; "" when absent or not a string.
std::string jstr(const json& j, const char* key);
/// Fixed decimals, "–" for NaN.
std::string fixed(double v, int decimals);
/// "97.60 %" of a fraction, "–" for NaN.
std::string percent(double fraction);
/// A shortest round-trip form of v (what the test parses back), "nan" for NaN.
std::string raw(double v);

/// Standard base64 (RFC 4648) of bytes.
std::string base64(const std::string& bytes);

/// A key figure: `key` and `value` go into data attributes so that a test reads them back.
struct Tile {
  std::string label;
  std::string text;    ///< what is shown
  std::string key;     ///< e.g. "coverage" (may be empty)
  double value = 0.0;  ///< the number behind `text` as the JSON holds it
  int state = 0;       ///< 1 good, -1 bad, 0 neutral
  std::string note;    ///< small line under the value
};
std::string tiles_html(const std::vector<Tile>& tiles);

/// A table cell: shown text and, for numbers, the value the sorter uses.
struct Cell {
  std::string html;  ///< already escaped
  double sort = NAN;
  static Cell text(const std::string& s);
  static Cell number(double v, int decimals, const std::string& unit = "");
};
/// A table with a head row; `cls` e.g. "sortable". `id` may be empty.
std::string table_html(const std::vector<std::string>& head, const std::vector<std::vector<Cell>>& rows, const std::string& cls,
                       const std::string& id = "");
/// Every scalar of a JSON object (nested objects flattened as "a.b"), arrays of scalars joined;
/// a key/value table. New keys of a result file appear here without code changes.
std::string parameters_html(const json& object);

/// Where images come from: relative to the page's folder, or embedded.
class Assets {
 public:
  Assets(fs::path page_dir, bool single_file) : page_dir_(std::move(page_dir)), single_(single_file) {}
  /// `src` for an image file (relative path, or a data URI with single_file). Throws kIo when an
  /// embedded file cannot be read.
  std::string src(const fs::path& file) const;
  /// An <a> to a result file, or the plain name with single_file (no other file goes with it).
  std::string link(const fs::path& file, const std::string& text) const;
  bool single_file() const { return single_; }
  const fs::path& page_dir() const { return page_dir_; }

 private:
  fs::path page_dir_;
  bool single_;
};

/// The 3D view of a result (its view3d.html) as a section: an iframe of the file beside the
/// page, or with single_file the page itself inside the iframe (srcdoc), so that the one file
/// still turns in 3D. Throws kIo when an embedded file cannot be read.
std::string view3d_html(const Assets& assets, const fs::path& view3d);

/// A marker on a map: metres in the map's frame.
struct MapMark {
  double x = 0.0, y = 0.0;
  std::string label;              ///< on the marker
  std::string kind;               ///< waypoint, added, hole, unsafe
  std::string title;              ///< first line of the popup
  std::vector<std::string> info;  ///< more lines
};

/// The pan/zoom viewer of one heatmap and its legend as HTML. `sidecar` is the parsed
/// *.map.json (null: the whole image is shown, no legend). `id` names the viewer (data-map).
std::string map_viewer_html(const Assets& assets, const fs::path& png, const json& sidecar, const std::vector<MapMark>& marks,
                            const std::string& id, const std::string& caption);

}  // namespace vantage::report::detail
