#pragma once
// Private: what the sections of the HTML report (html_report.cpp) share — one result file as
// read, the page's helpers (maps, input checksums, parameter tables, charts), and the interface
// each result kind's section implements (section_<kind>.cpp).
#include <array>
#include <cmath>
#include <filesystem>
#include <initializer_list>
#include <map>
#include <string>
#include <variant>
#include <vector>

#include "html_page.hpp"
#include "result_kinds.hpp"
#include "result_readers.hpp"
#include "vantage/core/types.hpp"
#include "vantage/report/html_report.hpp"
#include "vantage/report/svg_plot.hpp"

namespace vantage::report::detail {

// The share of a plan's waypoints marked as "adding least" in the per-waypoint chart: the
// candidates a crew lead would move or drop first (at least one).
inline constexpr double kLeastAddingShare = 0.125;
// Most waypoints a page lists one by one (map markers, table rows, chart bars): a plan of a
// million waypoints made a page of hundreds of MB that no browser opens, and its building took
// several KB per waypoint (issue 33). Above it the page says how many it left out; every
// waypoint stays in the result file.
inline constexpr std::size_t kMaxListedWaypoints = 2000;
// Longest series a profile plot draws: more points than pixels only make the page heavy.
inline constexpr std::size_t kMaxProfilePoints = 700;
// Default coverage a result is judged against when no file names a target.
inline constexpr double kDefaultTarget = 0.95;

struct Verdict {
  int state = 0;  // 1 good, -1 needs action, 0 information only
  std::string text;
};

/// A result file's typed record, as its reader (result_readers.hpp) reads it.
using Record =
    std::variant<AuditSummary, OptimizeSummary, WaypointsRecord, FillGapsRecord, TourRecord, TrajectoryRecord, FleetRecord>;
/// The record of a file of `kind` parsed as `j`. Throws what its reader throws.
Record record_from_json(ResultKind kind, const json& j, const std::string& path);

/// One result file of the folder.
struct Result {
  fs::path file;  // the result file
  ResultKind kind = ResultKind::kAudit;
  fs::path dir;     // its folder
  std::string rel;  // folder relative to the report root ("." for the root)
  json j;           // as parsed (its generic parts: parameters, inputs, warnings, the keys of later versions)
  Record record;    // its figures, through the file's reader
  std::map<std::string, std::size_t> listed_of;  // coverage.json: arrays cut while parsing (per waypoint, legs), their full sizes
  std::string anchor;
  Verdict verdict;
  const char* label() const { return result_file(kind).label; }
  const char* file_name() const { return result_file(kind).file; }
  template <class R>
  const R& as() const {
    return std::get<R>(record);
  }
};

/// The figures of one result that the folder's summary compares (NaN: the result has none).
struct Figures {
  double coverage = NAN;
  double gsd_p95_cm = NAN;
  double big_holes = 0.0;
  double unsafe_legs = NAN;
  double min_clearance_m = NAN, clearance_m = NAN;
};

/// One waypoint's bars of the per-waypoint chart (NaN areas: the result has none, e.g. video).
struct WaypointArea {
  std::size_t number = 0;  ///< 1-based
  double seen_m2 = NAN, unique_m2 = NAN;
};

/// A CSV as rows of named columns (the result CSVs: a header line, numbers). Empty when absent.
struct Csv {
  std::vector<std::string> head;
  std::vector<std::vector<double>> rows;
  int column(const std::string& name) const;
};
Csv read_csv(const fs::path& p);

/// The page being built: its options, its results, and the helpers every section uses.
class Page {
 public:
  Page(fs::path root, fs::path page, const HtmlReportOptions& options, const std::vector<Result>& results)
      : root_(std::move(root)),
        page_(std::move(page)),
        options_(options),
        assets_(page_.parent_path(), options.single_file),
        all_(results) {}

  const HtmlReportOptions& options() const { return options_; }
  const fs::path& root() const { return root_; }
  const Assets& assets() const { return assets_; }
  const std::vector<Result>& results() const { return all_; }
  /// The coverage `r` is judged against: --target-coverage, its own, a sibling plan's, else kDefaultTarget.
  double target_for(const Result& r) const;
  /// The result of `kind` in the same folder as `r`, or null.
  const Result* sibling(const Result& r, ResultKind kind) const;
  /// The input files' table with their sizes and SHA-256 (each file hashed once per page).
  std::string inputs(const json& list);
  /// The run's parameters (the named keys of its file, nested objects flattened) and its inputs.
  std::string parameters_and_inputs(const json& j, std::initializer_list<const char*> keys);
  /// The map viewer of `png` beside `r`, with `marks` (else its sidecar's waypoints) and the sidecar's holes.
  std::string map(const Result& r, const std::string& png, const std::vector<MapMark>& marks, const std::string& caption);
  /// Seen and unique area per waypoint, sorted by unique area; "" without waypoints or areas.
  std::string per_waypoint_chart(const std::vector<WaypointArea>& wps, const std::string& id);
  /// The waypoints a fill-gaps run added (its waypoints.csv rows at inserted_at).
  std::vector<Vec3> added_waypoints(const Result& fill) const;
  /// Links to those of `names` that exist beside `r`.
  std::string file_links(const Result& r, const std::vector<std::string>& names) const;

 private:
  fs::path root_, page_;
  HtmlReportOptions options_;
  Assets assets_;
  const std::vector<Result>& all_;
  std::map<std::string, std::string> sha_;  // canonical input path → SHA-256
};

/// One result kind's part of the page.
class Section {
 public:
  virtual ~Section() = default;
  /// The verdict line: the checks this kind of result passes or fails.
  virtual Verdict verdict(const Page& page, const Result& r) const = 0;
  /// The key figures at the top of its section.
  virtual std::vector<Tile> tiles(const Page& page, const Result& r) const = 0;
  /// What the folder's summary compares.
  virtual Figures figures(const Page& page, const Result& r) const = 0;
  /// The target coverage the result itself names (NaN: none).
  virtual double own_target(const Result&) const { return NAN; }
  /// The body: maps, plots, tables, parameters.
  virtual std::string body(Page& page, const Result& r) const = 0;
};

const Section& audit_section();
const Section& optimize_section();
const Section& waypoints_section();
const Section& fill_gaps_section();
const Section& tour_section();
const Section& trajectory_section();
const Section& fleet_section();
/// The section of `kind`.
const Section& section_of(ResultKind kind);

/// "coverage 97.60 % ≥ target 95.00 %" into `parts`; clears `ok` when below. Nothing for NaN.
void coverage_part(double coverage, double target, std::vector<std::string>& parts, bool& ok);
/// The coverage tile, good or bad against `target`.
Tile coverage_tile(const char* label, double coverage, const std::string& key, double target);
/// A verdict from its parts, " · " between them.
Verdict verdict_of(bool ok, const std::vector<std::string>& parts);
/// An area histogram of a result file ({"edges": […], "area_m2": […]}) as a bar chart; "" when absent.
std::string histogram_plot(const json& hist, const std::string& id, const std::string& unit, const std::string& title,
                           const std::string& x_label, int width_px);
/// The altitude and speed profiles side by side.
std::string profile_plots(const std::vector<SvgSeries>& altitude, const std::vector<SvgSeries>& speed);
/// Thins a profile to at most kMaxProfilePoints, keeping the first and last.
void thin(SvgSeries& s);
/// The --compare table of a tour or trajectory; "" without one.
std::string comparison_table(const json& cmp);
/// Escaped text.
std::string h(const std::string& s);

}  // namespace vantage::report::detail
