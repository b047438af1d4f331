// view3d.html: the page around the scene buffer (report/view3d.hpp).
#include <fmt/format.h>

#include <nlohmann/json.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "report/heatmap_render.hpp"
#include "report/html_page.hpp"
#include "report/view3d_assets.hpp"
#include "vantage/core/error.hpp"
#include "vantage/coverage/metrics.hpp"
#include "vantage/io/atomic_file.hpp"
#include "vantage/report/audit_files.hpp"
#include "vantage/report/fleet_files.hpp"
#include "vantage/report/gsd_map.hpp"
#include "vantage/report/svg_plot.hpp"
#include "vantage/report/view3d.hpp"

namespace vantage::report {

namespace {

using nlohmann::json;

// Holes outlined: the largest this many (their outlines are line segments; a survey with
// thousands of one-cell holes would draw a lace curtain).
constexpr std::size_t kOutlinedHoles = 50;
// The files of libjs-three the page inlines: three.js and its orbit controls.
constexpr const char* kThreeJs = "three.min.js";
constexpr const char* kOrbitControls = "examples/js/controls/OrbitControls.js";
// Waypoint numbers drawn at most (DOM labels follow the view every frame).
constexpr std::size_t kNumberedWaypoints = 400;

std::string hex(const cv::Vec3b& bgr) { return fmt::format("#{:02x}{:02x}{:02x}", bgr[2], bgr[1], bgr[0]); }

json xyz(const Vec3& v) { return json::array({v.x(), v.y(), v.z()}); }

std::string read_text(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  if (!in) return "";
  std::ostringstream o;
  o << in.rdbuf();
  return o.str();
}

// The legend of the multiplicity: the heatmap's bins and colours, with the area share of each.
json count_legend(const coverage::Target& t, const coverage::CoverageResult& r, const std::vector<double>* count_area_m2) {
  std::uint32_t top = 0;
  for (std::uint32_t c : r.count) top = std::max(top, c);
  if (count_area_m2)
    for (std::size_t k = 0; k < count_area_m2->size(); ++k)
      if ((*count_area_m2)[k] > 0.0) top = std::max(top, static_cast<std::uint32_t>(std::min<std::size_t>(k, UINT32_MAX)));
  const detail::CountBins bins = detail::make_count_bins(top);
  std::vector<double> area(static_cast<std::size_t>(bins.bins) + 1, 0.0);
  double total = 0.0;
  if (count_area_m2)
    for (std::size_t k = 0; k < count_area_m2->size(); ++k)
      area[static_cast<std::size_t>(bins.bin_of(static_cast<std::uint32_t>(k)))] += (*count_area_m2)[k],
          total += (*count_area_m2)[k];
  else
    for (std::size_t s = 0; s < t.size(); ++s)
      area[static_cast<std::size_t>(bins.bin_of(r.count[s]))] += t.area_m2[s], total += t.area_m2[s];
  json rows = json::array();
  rows.push_back({{"bin", 0},
                  {"label", "never seen"},
                  {"colour", hex(detail::never_seen_colour())},
                  {"share", total > 0 ? area[0] / total : 0.0}});
  for (int b = 1; b <= bins.bins; ++b)
    rows.push_back({{"bin", b},
                    {"label", bins.label(b)},
                    {"colour", hex(detail::count_colour(b))},
                    {"share", total > 0 ? area[b] / total : 0.0}});
  json colours = json::array();
  for (int b = 1; b <= detail::kMaxCountBins; ++b) colours.push_back(hex(detail::count_colour(b)));
  return {{"rows", rows},
          {"colours", colours},
          {"bins", bins.bins},
          {"never_seen", hex(detail::never_seen_colour())},
          {"neutral", hex(detail::no_surface_colour())}};
}

// `n` evenly spaced stops of the GSD maps' viridis ramp (gsd_map.cpp: 256 steps, OpenCV's).
json viridis_stops(int n) {
  cv::Mat ramp(1, n, CV_8UC1), colours;
  for (int k = 0; k < n; ++k) ramp.at<std::uint8_t>(0, k) = static_cast<std::uint8_t>(std::lround(k * 255.0 / (n - 1)));
  cv::applyColorMap(ramp, colours, cv::COLORMAP_VIRIDIS);
  json stops = json::array();
  for (int k = 0; k < n; ++k) stops.push_back(hex(colours.at<cv::Vec3b>(0, k)));
  return stops;
}

// The GSD scale of the GSD maps (gsd_map.hpp), as 32 stops of the same viridis ramp; null without GSD.
json gsd_legend(const coverage::CoverageResult& r) {
  if (std::none_of(r.best_gsd_cm.begin(), r.best_gsd_cm.end(), [](float g) { return std::isfinite(g); })) return nullptr;
  const auto [lo, hi] = gsd_scale({r.best_gsd_cm});
  return {{"lo_cm", lo}, {"hi_cm", hi}, {"stops", viridis_stops(32)}};
}

// The per-sample values of the revisit and reconstructability modes (empty when not measured).
View3dLayers view3d_layers(const View3dInput& in, std::vector<double>& revisit_edges, double& recon_hi) {
  View3dLayers l;
  if (in.revisit && in.revisit->revisit_s.size() == in.target->size()) {
    revisit_edges = revisit_bin_edges(coverage::summarize_revisit(*in.target, *in.revisit).max_s);
    for (float v : in.revisit->revisit_s) l.revisit_bin.push_back(revisit_bin(v, revisit_edges));
  }
  if (in.recon_samples && in.reconstruction && in.recon_samples->recon.size() == in.target->size()) {
    l.recon_q = reconstructability_values(*in.recon_samples);
    recon_hi = reconstructability_scale_hi(*in.reconstruction, l.recon_q);
  }
  return l;
}

// revisit.png's legend (fleet_files.cpp): its bins' labels in the count palette; null without.
json revisit_legend(const std::vector<double>& edges, const View3dBuffer& b) {
  if (!b.has_revisit) return nullptr;
  json rows = json::array();
  double lo = 0.0;
  for (std::size_t k = 0; k < edges.size(); ++k) {
    rows.push_back({{"bin", k + 1},
                    {"label", fmt::format("{:g} - {:g} s", lo, edges[k])},
                    {"colour", hex(detail::count_colour(static_cast<int>(k) + 1))}});
    lo = edges[k];
  }
  return {{"offset", b.revisit_offset}, {"rows", rows}, {"never", "never seen"}};
}

// reconstructability.png's scale: 0 … hi on the full 256-step ramp, under 2 views magenta; null without.
json recon_legend(const View3dInput& in, double hi, const View3dBuffer& b) {
  if (!b.has_recon) return nullptr;
  return {{"offset", b.recon_offset},
          {"unit", b.recon_unit},
          {"lo", 0.0},
          {"hi", hi},
          {"target", in.reconstruction->options.target},
          {"stops", viridis_stops(256)},
          {"missing", fmt::format("#{:02x}{:02x}{:02x}", kGsdMissingRgb[0], kGsdMissingRgb[1], kGsdMissingRgb[2])},
          {"missing_label", "fewer than 2 views within dmax"}};
}

// The outlines of the largest holes of a raster target: the edges between a hole's cell and a
// cell outside it, at the cell's height, as flat [x0, y0, z0, x1, y1, z1, …].
json hole_outlines(const coverage::Target& t, const coverage::CoverageResult& r) {
  json out = json::array();
  if (!t.is_raster()) return out;
  std::vector<std::int32_t> label;
  coverage::find_holes(t, r.count, &label);
  auto hole_at = [&](int i, int j) {
    if (i < 0 || j < 0 || i >= t.nx || j >= t.ny) return -1;
    return label[static_cast<std::size_t>(j) * t.nx + i];
  };
  const double d = t.resolution_m;
  for (int j = 0; j < t.ny; ++j)
    for (int i = 0; i < t.nx; ++i) {
      const int h = hole_at(i, j);
      if (h < 0 || static_cast<std::size_t>(h) >= kOutlinedHoles) continue;
      const int s = t.cell_sample[static_cast<std::size_t>(j) * t.nx + i];
      const double z = s >= 0 ? t.z[static_cast<std::size_t>(s)] : 0.0, x = t.x0 + i * d, y = t.y0 + j * d;
      auto edge = [&](double x0, double y0, double x1, double y1) {
        for (double v : {x0, y0, z, x1, y1, z}) out.push_back(v);
      };
      if (hole_at(i - 1, j) != h) edge(x, y, x, y + d);
      if (hole_at(i + 1, j) != h) edge(x + d, y, x + d, y + d);
      if (hole_at(i, j - 1) != h) edge(x, y, x + d, y);
      if (hole_at(i, j + 1) != h) edge(x, y + d, x + d, y + d);
    }
  return out;
}

json cameras_json(const View3dInput& in) {
  json cams = json::array();
  const auto* r = in.result;
  for (std::size_t k = 0; k < in.cameras.size(); ++k) {
    const auto& c = in.cameras[k];
    // A cone looks straight down whatever the attitude (camera/cone.hpp); a frustum along it.
    const camera::Pose pose{c.position, in.visibility && in.visibility->frustum ? c.attitude : camera::Attitude{0.0, -90.0, 0.0}};
    const camera::CameraAxes ax = camera::axes_of(pose);
    json j = {{"p", xyz(c.position)},          {"f", xyz(ax.forward)},        {"u", xyz(ax.up)},   {"yaw", c.attitude.yaw_deg},
              {"pitch", c.attitude.pitch_deg}, {"roll", c.attitude.roll_deg}, {"source", c.source}};
    if (r && k < r->camera_seen_area_m2.size()) j["seen_m2"] = r->camera_seen_area_m2[k];
    if (r && k < r->camera_unique_area_m2.size()) j["unique_m2"] = r->camera_unique_area_m2[k];
    cams.push_back(j);
  }
  return cams;
}

json shape_json(const coverage::VisibilityOptions* v) {
  if (v && v->frustum)
    return {{"kind", "frustum"}, {"tan_right", v->frustum->tan_half_right()}, {"tan_up", v->frustum->tan_half_up()}};
  return {{"kind", "cone"}, {"half_angle_deg", v ? 0.5 * v->cone.fov_deg : 45.0}};
}

json spec_json(const View3dInput& in, const View3dSurface& s, const View3dBuffer& b, const std::vector<double>& revisit_edges,
               double recon_hi) {
  json spec = {
      {"title", in.title},
      {"decimation", in.merged.empty() ? s.decimation : in.merged + (s.decimation.empty() ? "" : "; " + s.decimation)},
      {"source_triangles", s.source_triangles + 2 * (std::max(in.merged_from_cells, in.target->size()) - in.target->size())},
      {"faces", b.faces},
      {"vertices", b.vertices},
      {"origin", xyz(b.origin)},
      {"step", xyz(b.step)},
      {"index_offset", b.index_offset},
      {"count_offset", b.count_offset},
      {"gsd_offset", b.gsd_offset},
      {"target", in.target->is_surface() ? "surface" : "raster"},
      {"counts", count_legend(*in.target, *in.result, in.count_area_m2)},
      {"gsd", gsd_legend(*in.result)},
      {"revisit", revisit_legend(revisit_edges, b)},
      {"recon", recon_legend(in, recon_hi, b)},
      {"shape", shape_json(in.visibility)},
      {"cameras", cameras_json(in)},
      {"holes", hole_outlines(*in.target, *in.result)},
      {"holes_outlined", kOutlinedHoles},
      {"numbered", kNumberedWaypoints}};
  json wps = json::array(), paths = json::array(), obs = json::array();
  for (const Vec3& w : in.waypoints) wps.push_back(xyz(w));
  for (const auto& p : in.paths) {
    json line = json::array();
    for (const Vec3& v : p) line.push_back(xyz(v));
    paths.push_back(line);
  }
  // A fleet: each path in its aircraft's series colour, the legend one row per aircraft.
  if (!in.path_aircraft.empty()) {
    json aircraft = json::array(), of_path = json::array();
    std::size_t top = 0;
    for (std::size_t u : in.path_aircraft) of_path.push_back(u), top = std::max(top, u);
    for (std::size_t u = 1; u <= top; ++u) aircraft.push_back({{"uav", u}, {"colour", series_colour(u - 1)}});
    spec["aircraft"] = aircraft, spec["path_aircraft"] = of_path;
  }
  for (const auto& [p, label] : in.observers) obs.push_back({{"p", xyz(p)}, {"label", label}});
  json lost = json::array();
  for (const auto& [from, to] : in.sight_lost)
    for (double v : {from.x(), from.y(), from.z(), to.x(), to.y(), to.z()}) lost.push_back(v);
  spec["waypoints"] = wps, spec["paths"] = paths, spec["observers"] = obs, spec["sight_lost"] = lost;
  if (in.site->georef) spec["crs"] = in.site->georef->crs_name();
  return spec;
}

// The template's placeholders filled in their order, each searched after the last one filled,
// so that a title holding "@SPEC@" stays a title.
std::string fill_template(const std::vector<std::pair<std::string, std::string>>& values) {
  const std::string t = detail::kView3dHtml;
  std::string page;
  std::size_t from = 0;
  for (const auto& [key, value] : values) {
    const auto at = t.find(key, from);
    if (at == std::string::npos) throw Error(ErrorCategory::kInternal, "view3d template: no " + key);
    page.append(t, from, at - from).append(value);
    from = at + key.size();
  }
  return page.append(t, from, std::string::npos);
}

}  // namespace

bool view3d_available(const std::string& three_js_dir) {
  const std::filesystem::path dir(three_js_dir);
  return std::filesystem::is_regular_file(dir / kThreeJs) && std::filesystem::is_regular_file(dir / kOrbitControls);
}

std::vector<View3dCamera> view3d_cameras(const coverage::Audit& audit, const std::string& source) {
  std::vector<View3dCamera> cams;
  for (std::size_t k = 0; k < audit.cameras.size(); ++k)
    cams.push_back({audit.cameras[k], k < audit.poses.size() ? audit.poses[k].attitude : camera::Attitude{}, source});
  return cams;
}

std::vector<View3dCamera> view3d_cameras(const std::vector<Vec3>& positions, const std::string& source) {
  std::vector<View3dCamera> cams;
  for (const Vec3& p : positions) cams.push_back({p, camera::Attitude{}, source});
  return cams;
}

std::string write_view3d_html(const std::string& path, const View3dInput& in) {
  if (!in.site || !in.target || !in.result)
    throw Error(ErrorCategory::kInternal, "write_view3d_html: site, target and result needed");
  if (in.target->is_surface() && !in.surface) return "no view3d.html: a surface target without its per-face metrics";
  if (!in.target->is_surface() && !in.target->is_raster()) return "no view3d.html: the target is neither a raster nor a surface";
  const std::filesystem::path dir(in.three_js_dir);
  const std::string three = read_text(dir / kThreeJs), orbit = read_text(dir / kOrbitControls);
  if (three.empty() || orbit.empty())
    return fmt::format("no view3d.html: three.js is not installed ({} missing; Debian: apt-get install libjs-three)",
                       (dir / (three.empty() ? kThreeJs : kOrbitControls)).string());
  // Halve the triangle budget until the page fits its byte budget too.
  std::size_t budget = in.max_triangles;
  std::vector<double> revisit_edges;
  double recon_hi = 0.0;
  const View3dLayers layers = view3d_layers(in, revisit_edges, recon_hi);
  for (;;) {
    const View3dSurface s = view3d_surface(*in.site, *in.target, *in.result, in.surface, budget, &layers);
    const View3dBuffer b = encode_view3d_surface(s);
    // "</" inside the JSON would close its script element.
    std::string spec = spec_json(in, s, b, revisit_edges, recon_hi).dump();
    for (std::size_t at = 0; (at = spec.find("</", at)) != std::string::npos; at += 3) spec.replace(at, 2, "<\\/");
    const std::string page = fill_template({{"@TITLE@", xml_escape(in.title)},
                                            {"@SPEC@", spec},
                                            {"@BUFFER@", detail::base64(b.bytes)},
                                            {"@THREE@", three + "\n" + orbit},
                                            {"@VIEWER@", detail::kView3dJs}});
    if (page.size() > kView3dMaxPageBytes && budget > 1000) {
      budget /= 2;
      continue;
    }
    io::write_file_atomically(path, [&](std::ostream& o) { o << page; });
    return "";
  }
}

}  // namespace vantage::report
