#include "vantage/report/audit_files.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>

#include "report/sight_map.hpp"
#include "vantage/core/clock.hpp"
#include "vantage/core/error.hpp"
#include "vantage/io/georeference.hpp"
#include "vantage/report/coverage_json.hpp"
#include "vantage/report/coverage_ply.hpp"
#include "vantage/report/facade_render.hpp"
#include "vantage/report/geopackage.hpp"
#include "vantage/report/gsd_map.hpp"
#include "vantage/report/heatmap.hpp"
#include "vantage/report/text.hpp"
#include "vantage/report/view3d.hpp"

namespace vantage::report {

namespace {

// lat_min, lon_min, lat_max, lon_max of the target's raster.
std::array<double, 4> geographic_bounds(const io::Georeference& g, const coverage::Target& t) {
  return io::geographic_bounds(g, Vec2(t.x0, t.y0), Vec2(t.x0 + t.nx * t.resolution_m, t.y0 + t.ny * t.resolution_m));
}

AuditContext audit_context(const AuditFiles& f) {
  const auto& a = *f.audit;
  const auto& vis = f.settings.visibility;
  AuditContext ctx;
  ctx.warnings = a.warnings;
  for (const auto& note : f.plan->report.notes) ctx.warnings.push_back(note);
  for (const auto& note : f.camera_notes) ctx.warnings.push_back(note);
  ctx.legs = a.legs;
  ctx.clearance_m = f.settings.clearance_m;
  ctx.inputs = f.site->inputs;
  if (!f.plan->source.empty()) ctx.inputs.push_back(f.plan->source);
  if (f.photos && f.photos->source != f.plan->source) ctx.inputs.push_back(f.photos->source);
  ctx.photos = f.photos;
  ctx.flown = f.flown;
  ctx.waypoints = f.plan->waypoints;
  ctx.altitudes = f.plan->report.waypoints;
  ctx.cameras = a.cameras.size();
  ctx.mode = a.video ? "video" : f.camera_model == "events" ? "events" : "photo";
  ctx.camera_model_reason = f.camera_model_reason;
  ctx.camera_positions = a.cameras;
  ctx.camera_sources = f.camera_sources;
  ctx.camera_items = f.camera_items;
  ctx.camera_events = f.camera_counts;
  if (ctx.camera_sources.empty()) {
    // Callers that set no sources (fleet, trajectory): the cameras are the waypoints or along-track.
    ctx.camera_source_fallback = a.video ? "along_track" : "waypoint";
    ctx.camera_events[ctx.camera_source_fallback] = a.cameras.size();
  }
  ctx.along_track_step_m = f.settings.along_track_m.value_or(0.0);
  ctx.along_track_source = f.along_track_source;
  ctx.video_step_m = f.video_step_m;
  ctx.video_step_source = f.video_step_source;
  ctx.fov_deg = vis.cone.fov_deg;
  ctx.pixel_pitch_um = vis.optics.pixel_pitch_um;
  ctx.focal_mm = vis.optics.focal_mm;
  ctx.max_range_m = std::isfinite(vis.max_range_m) ? vis.max_range_m : 0.0;
  ctx.max_gsd_cm = std::isfinite(vis.max_gsd_cm) ? vis.max_gsd_cm : 0.0;
  ctx.max_incidence_deg = vis.max_incidence_deg;
  ctx.frustum = vis.frustum;
  ctx.camera_preset = f.camera_preset;
  ctx.poses = a.poses;
  ctx.surface = a.surface ? &*a.surface : nullptr;
  ctx.triangles = f.site->triangles;
  ctx.threads = f.threads;
  ctx.trace_seconds = a.trace_seconds;
  ctx.line_of_sight = f.line_of_sight;
  ctx.rth = f.rth;
  ctx.gcps = f.gcps;
  ctx.reconstruction = f.reconstruction;
  ctx.recon_dmax_source = f.recon_dmax_source;
  ctx.reachability = f.reachability;
  if (f.site->georef) {
    ctx.crs = f.site->georef->crs_name();
    if (f.target->is_raster()) ctx.geographic_bounds = geographic_bounds(*f.site->georef, *f.target);
  }
  return ctx;
}

// Every unsafe spot gets a cross; only the worst few get a label, or labels would bury the map
// (a long survey over a ridge can have a hundred).
std::vector<MapMarker> unsafe_leg_markers(const coverage::Audit& a, double clearance_m) {
  constexpr std::size_t kLabelledLegs = 12;
  const auto unsafe = a.unsafe_legs(clearance_m);
  auto worst = unsafe;
  std::stable_sort(worst.begin(), worst.end(), [](const scene::LegClearance* x, const scene::LegClearance* y) {
    return x->intersects != y->intersects ? x->intersects : x->min_clearance_m < y->min_clearance_m;
  });
  if (worst.size() > kLabelledLegs) worst.resize(kLabelledLegs);
  std::vector<MapMarker> markers;
  for (const auto* l : unsafe) {
    std::string label;
    if (std::find(worst.begin(), worst.end(), l) != worst.end())
      label =
          fmt::format("leg {}-{} {}", l->from + 1, l->to + 1,
                      l->intersects ? std::string("hits geometry") : fmt::format("{} m", static_cast<int>(l->min_clearance_m)));
    markers.push_back({l->at.head<2>(), label});
  }
  return markers;
}

// The legs split where the pilot's line of sight is lost.
void add_sight(HeatmapInput& hm, const coverage::LineOfSight& los, const std::vector<Vec3>& waypoints) {
  for (const auto& leg : los.legs) {
    if (los.pilots.empty() || leg.from >= waypoints.size() || leg.to >= waypoints.size() || leg.length_m <= 0) continue;
    const Vec3 a = waypoints[leg.from], d = (waypoints[leg.to] - a) / leg.length_m;
    auto xy = [&](double t) { return Vec2((a + t * d).head<2>()); };
    double t = 0.0;
    for (const auto& [lo, hi] : leg.lost) {
      if (lo > t) hm.sight.push_back({xy(t), xy(lo), false});
      hm.sight.push_back({xy(lo), xy(hi), true});
      t = hi;
    }
    if (t < leg.length_m) hm.sight.push_back({xy(t), xy(leg.length_m), false});
  }
}

// The heatmap of `target` with these counts (the audit's own, or a tiled audit's reduced raster).
HeatmapInput audit_heatmap(const AuditFiles& f, const coverage::Target& target, std::vector<std::uint32_t> count) {
  const auto& a = *f.audit;
  HeatmapInput hm;
  hm.target = &target;
  hm.count = std::move(count);
  // The best GSD splits a map that the counts cannot (heatmap.hpp); a reduced raster has none.
  if (&target == f.target) hm.gsd_cm = plain_copy(a.result.best_gsd_cm);
  hm.waypoints = a.waypoints;
  // An events audit traces the trigger positions, not the waypoints: the map shows both.
  if (f.camera_model == "events") hm.cameras = a.cameras;
  // What was flown: where the photos were taken, beside the plan's waypoints.
  if (f.camera_model == "photos") hm.cameras = a.cameras, hm.cameras_label = "photo position";
  hm.draw_path = a.video || !a.legs.empty();
  if (f.hillshade) hm.hillshade = hillshade(target);
  hm.warnings = unsafe_leg_markers(a, f.settings.clearance_m);
  if (f.gcps)
    for (const auto& g : *f.gcps)
      if (!g.ok())
        hm.warnings.push_back(
            {g.position.head<2>(), fmt::format("GCP {}: {} photo{}", g.id, g.photos(), g.photos() == 1 ? "" : "s")});
  if (f.line_of_sight) add_sight(hm, *f.line_of_sight, a.waypoints);
  detail::add_sight_markers(hm, f.line_of_sight, f.rth);
  // Photos (or a log's camera events) are the cameras of a flown audit; the plan, when given, only its waypoints.
  const std::string cameras = f.camera_model == "photos" ? fmt::format("{} photos", a.cameras.size())
                              : a.video                  ? fmt::format("{} waypoints (video)", a.waypoints.size())
                              : f.camera_model == "events"
                                  ? fmt::format("{} waypoints, {} camera events", a.waypoints.size(), a.cameras.size())
                                  : fmt::format("{} waypoints", a.waypoints.size());
  const std::string planned =
      f.camera_model == "photos" && !a.waypoints.empty() ? fmt::format(", {} planned waypoints", a.waypoints.size()) : "";
  hm.title = fmt::format("{} - coverage {} of {}, {}{}", f.site->label, percent_text(a.metrics.coverage),
                         area_text(a.metrics.target_area_m2), cameras, planned);
  return hm;
}

// Planned vs flown: the planned cameras that got no photo, crossed on the map (the first few labelled).
void add_missing_photos(HeatmapInput& hm, const coverage::FlownComparison& flown) {
  constexpr std::size_t kLabelled = 12;
  for (std::size_t n = 0; n < flown.missing_photos.size(); ++n) {
    const std::size_t k = flown.missing_photos[n];
    if (k >= flown.planned_cameras.size()) continue;
    hm.warnings.push_back(
        {flown.planned_cameras[k].head<2>(), n < kLabelled ? fmt::format("no photo at planned {}", k + 1) : ""});
  }
}

// coverage_planned.png: what the plan's cameras would have seen, on the flown map's frame and
// colours, the planned cameras drawn and the missing photos crossed (report.html shows the two side by side).
void write_planned_heatmap(io::StagedDirectory& out, const AuditFiles& f, const HeatmapInput& flown_map) {
  const auto& c = *f.flown;
  HeatmapInput hm;
  hm.target = flown_map.target;
  hm.count = c.planned_count;
  hm.waypoints = f.audit->waypoints;
  // The plan's trigger positions when they are not its waypoints.
  if (f.audit->waypoints != c.planned_cameras) hm.cameras = c.planned_cameras;
  hm.draw_path = flown_map.draw_path;
  hm.hillshade = flown_map.hillshade;
  add_missing_photos(hm, c);
  hm.title = fmt::format("{} - planned: coverage {}, {} planned cameras, {} without a photo", f.site->label,
                         percent_text(c.coverage_planned), c.planned_cameras.size(), c.missing_photos.size());
  write_coverage_heatmap(out.path("coverage_planned.png"), std::move(hm), out.path("coverage_planned.map.json"));
}

// coverage.gpkg's layers of an audit: the plan's waypoints and legs, the traced cameras'
// footprints, the holes (an untiled raster audit) and the photos.
GpkgContent audit_gpkg(const AuditFiles& f, const coverage::Target* target) {
  const auto& a = *f.audit;
  GpkgContent c;
  c.site = f.site;
  c.visibility = &f.settings.visibility;
  c.waypoints = f.plan->waypoints;
  set_audit(c, a, target);
  c.cameras_are_waypoints = !a.video && f.camera_model == "waypoints" && a.cameras.size() == c.waypoints.size();
  c.legs_layer = true;
  c.legs = a.legs;
  c.clearance_m = f.settings.clearance_m;
  c.line_of_sight = f.line_of_sight;
  c.photos = f.photos;
  return c;
}

// reconstructability.png: q per cell on the GSD map's scalar path, its colour bar from 0; cells
// with fewer than two views within d_max magenta.
void write_reconstructability_map(io::StagedDirectory& out, const AuditFiles& f) {
  const coverage::SampleReconstruction& rs = *f.recon_samples;
  const coverage::Reconstruction& rec = *f.reconstruction;
  GsdMapInput in;
  in.target = f.target;
  in.best_gsd_cm = reconstructability_values(rs);
  in.waypoints = f.audit->waypoints;
  in.scale_lo_cm = 0.0;
  in.scale_hi_cm = reconstructability_scale_hi(rec, in.best_gsd_cm);
  in.quantity.assign(1, 'q');  // (GCC 12 reports a false -Wrestrict on assigning a 1-char literal here)
  in.unit.clear();
  in.legend_heading = "reconstructability q (sum over view pairs)";
  in.missing_label = "fewer than 2 views within dmax";
  in.title = fmt::format("{} - reconstructability: q >= {:.2f} on {} of the area, p05 {:.2f}; {} block{}, dmax {:.0f} m",
                         f.site->label, rec.options.target, percent_text(rec.share_at_target), rec.p05, rec.graph.blocks.size(),
                         rec.graph.blocks.size() == 1 ? "" : "s", rec.options.dmax_m);
  write_gsd_map(out.path("reconstructability.png"), in, out.path("reconstructability.map.json"));
}

// view3d.html of an untiled audit: its surface, cameras, path and observers.
View3dInput audit_view3d(const AuditFiles& f) {
  const auto& a = *f.audit;
  View3dInput v;
  v.site = f.site;
  v.target = f.target;
  v.result = &a.result;
  v.surface = a.surface ? &*a.surface : nullptr;
  v.visibility = &f.settings.visibility;
  v.recon_samples = f.recon_samples, v.reconstruction = f.reconstruction;
  for (std::size_t k = 0; k < a.cameras.size(); ++k) {
    const std::string source = k < f.camera_sources.size()  ? f.camera_sources[k]
                               : f.camera_model == "photos" ? "photo"
                               : a.video                    ? "along-track"
                                                            : "waypoint";
    v.cameras.push_back({a.cameras[k], k < a.poses.size() ? a.poses[k].attitude : camera::Attitude{}, source});
  }
  v.waypoints = a.waypoints;
  if (a.video || !a.legs.empty()) v.paths.push_back(a.waypoints);
  if (f.line_of_sight) {
    const auto& los = *f.line_of_sight;
    for (const auto& o : los.pilots) v.observers.emplace_back(o.position, o.label);
    for (const auto& o : los.radios) v.observers.emplace_back(o.position, o.label);
    for (const auto& leg : los.legs) {
      if (los.pilots.empty() || leg.from >= a.waypoints.size() || leg.to >= a.waypoints.size() || leg.length_m <= 0) continue;
      const Vec3 p = a.waypoints[leg.from], d = (a.waypoints[leg.to] - p) / leg.length_m;
      for (const auto& [lo, hi] : leg.lost) v.sight_lost.emplace_back(p + lo * d, p + hi * d);
    }
  }
  v.title = fmt::format("{} - coverage {} of {}, {} cameras", f.site->label, percent_text(a.metrics.coverage),
                        area_text(a.metrics.target_area_m2), a.cameras.size());
  return v;
}

void write_json(const std::string& path, const AuditFiles& f, const std::vector<std::string>& notes) {
  AuditContext ctx = audit_context(f);
  for (const auto& n : notes) ctx.warnings.push_back(n);
  ctx.seconds = seconds_since(f.started);
  write_coverage_json(path, *f.target, f.audit->result, f.audit->metrics, ctx);
}

}  // namespace

std::vector<float> reconstructability_values(const coverage::SampleReconstruction& rs) {
  std::vector<float> q(rs.recon.size());
  for (std::size_t s = 0; s < rs.recon.size(); ++s) q[s] = s < rs.views.size() && rs.views[s] >= 2 ? rs.recon[s] : NAN;
  return q;
}

// Up to the 99th percentile of q (a dense survey sums many pairs), at least twice the target.
double reconstructability_scale_hi(const coverage::Reconstruction& rec, const std::vector<float>& values) {
  return std::max(2.0 * rec.options.target, gsd_scale({values}).second);
}

GeoFrame geo_frame(const site::Site& site) {
  GeoFrame geo;
  if (site.georef) {
    geo.crs_wkt = site.georef->definition();
    geo.offset = site.georef->origin();
  }
  return geo;
}

void write_audit_files(io::StagedDirectory& out, const AuditFiles& f) {
  const auto& a = *f.audit;
  const GeoFrame geo = geo_frame(*f.site);
  if (a.surface) {
    // A surface target has no raster: the mesh itself carries the coverage.
    write_coverage_ply(out.path("coverage.ply"), f.site->mesh, a.surface->face_seen_count, a.surface->face_coverage,
                       &a.surface->face_median_count);
    FacadeRenderInput fr;
    fr.scene = &f.site->scene;
    fr.mesh_first_face = &f.site->mesh_first_face;
    fr.mesh = &f.site->mesh;
    fr.target = f.target;
    fr.sample_count = &a.result.count;
    for (std::size_t k = 0; k < a.cameras.size(); ++k)
      fr.cameras.push_back({a.cameras[k], k < a.poses.size() ? a.poses[k].attitude : camera::Attitude{}});
    const auto& fc = a.surface->classes[static_cast<int>(coverage::SurfaceClass::kFacade)];
    const auto& rc = a.surface->classes[static_cast<int>(coverage::SurfaceClass::kRoof)];
    fr.title = fmt::format("{} - surface coverage {}: facades {} (2+ directions {}), roofs {}; {} cameras", f.site->label,
                           percent_text(a.metrics.coverage), percent_text(fc.coverage), percent_text(fc.multi_view_share),
                           percent_text(rc.coverage), a.cameras.size());
    write_facades_png(out.path("facades.png"), fr);
  } else {
    HeatmapInput flown = audit_heatmap(f, *f.target, plain_copy(a.result.count));
    if (f.flown) {
      add_missing_photos(flown, *f.flown);
      write_planned_heatmap(out, f, flown);
    }
    write_coverage_heatmap(out.path("coverage.png"), std::move(flown), out.path("coverage.map.json"));
    write_coverage_geotiff(out.path("coverage.tif"), *f.target, a.result, geo,
                           f.recon_samples ? &f.recon_samples->recon : nullptr);
    write_holes_geojson(out.path("holes.geojson"), *f.target, a.result, geo, f.reach_samples);
    if (f.recon_samples && f.reconstruction) write_reconstructability_map(out, f);
  }
  if (f.samples_csv) write_samples_csv(out.path("samples.csv"), *f.target, a.result, f.recon_samples, f.reach_samples);
  write_coverage_gpkg_if_georeferenced(out, audit_gpkg(f, f.target));
  std::vector<std::string> notes;
  if (f.view3d)
    if (std::string note = write_view3d_html(out.path("view3d.html"), audit_view3d(f)); !note.empty()) notes.push_back(note);
  write_json(out.path("coverage.json"), f, notes);
}

void write_audit_json(const std::string& path, const AuditFiles& f) { write_json(path, f, {}); }

TiledAuditFiles::TiledAuditFiles(io::StagedDirectory& out, const site::Site& site, const coverage::RasterFrame& frame)
    : out_(out), frame_(frame) {
  factor_ = std::max(1, (std::max(frame.nx, frame.ny) + kTiledHeatmapCells - 1) / kTiledHeatmapCells);
  rnx_ = (frame.nx + factor_ - 1) / factor_;
  rny_ = (frame.ny + factor_ - 1) / factor_;
  const std::size_t n = static_cast<std::size_t>(rnx_) * rny_;
  least_.assign(n, UINT32_MAX);
  zsum_.assign(n, 0.0);
  cells_.assign(n, 0);
  gsd_.assign(n, 0.0f);
  tif_ = std::make_unique<CoverageGeoTiffWriter>(out.path("coverage.tif"), frame, geo_frame(site));
}

TiledAuditFiles::~TiledAuditFiles() = default;

void TiledAuditFiles::add(const coverage::Target& band, const coverage::CoverageResult& r) {
  tif_->write(band, r);
  for (std::size_t s = 0; s < band.size(); ++s) {
    const int i = band.cell[s] % band.nx, j = band.row0 + band.cell[s] / band.nx;
    const std::size_t c = static_cast<std::size_t>(j / factor_) * rnx_ + static_cast<std::size_t>(i / factor_);
    least_[c] = std::min(least_[c], r.count[s]);
    if (s < r.best_gsd_cm.size() && std::isfinite(r.best_gsd_cm[s])) gsd_[c] = std::max(gsd_[c], r.best_gsd_cm[s]);
    zsum_[c] += band.z[s];
    ++cells_[c];
  }
}

coverage::Target TiledAuditFiles::merged_target(int k, coverage::CoverageResult& cells) const {
  // k = 1: the reduced cells as they are; else merged k × k into local copies.
  const int mx = (rnx_ + k - 1) / k, my = (rny_ + k - 1) / k;
  std::vector<std::uint32_t> least, members;
  std::vector<double> zsum;
  std::vector<float> gsd;
  if (k > 1) {
    const std::size_t n = static_cast<std::size_t>(mx) * my;
    least.assign(n, UINT32_MAX), members.assign(n, 0), zsum.assign(n, 0.0), gsd.assign(n, 0.0f);
    for (std::size_t c = 0; c < least_.size(); ++c) {
      if (cells_[c] == 0) continue;
      const std::size_t m = (c / rnx_ / k) * mx + (c % rnx_) / k;
      least[m] = std::min(least[m], least_[c]), members[m] += cells_[c], zsum[m] += zsum_[c], gsd[m] = std::max(gsd[m], gsd_[c]);
    }
  }
  const auto& L = k > 1 ? least : least_;
  const auto& N = k > 1 ? members : cells_;
  const auto& Z = k > 1 ? zsum : zsum_;
  const auto& G = k > 1 ? gsd : gsd_;
  coverage::Target t;
  t.x0 = frame_.x0, t.y0 = frame_.y0, t.resolution_m = frame_.resolution_m * factor_ * k;
  t.nx = mx, t.ny = my;
  t.cell_state.assign(L.size(), coverage::CellState::kNoSurface);
  t.cell_sample.assign(L.size(), -1);
  for (std::size_t c = 0; c < L.size(); ++c) {
    if (N[c] == 0) continue;
    const Vec2 p = t.cell_centre(static_cast<int>(c % mx), static_cast<int>(c / mx));
    t.cell_state[c] = coverage::CellState::kTarget;
    t.cell_sample[c] = static_cast<std::int32_t>(t.size());
    t.add_sample(Vec3(p.x(), p.y(), Z[c] / N[c]), Vec3::UnitZ(), N[c] * frame_.resolution_m * frame_.resolution_m);
    t.cell.back() = static_cast<std::int32_t>(c);
    cells.count.push_back(L[c]);
    cells.best_gsd_cm.push_back(L[c] > 0 && G[c] > 0.0f ? G[c] : std::numeric_limits<float>::infinity());
  }
  return t;
}

void TiledAuditFiles::finish(const AuditFiles& files) {
  const auto& a = *files.audit;
  if (!a.tiling) throw Error(ErrorCategory::kInternal, "TiledAuditFiles::finish needs a tiled audit");
  tif_->close();
  // The reduced raster as a target of its own: one sample per reduced cell that holds a target cell.
  {  // the heatmap's target and copies go before the 3D view's: a tiled audit runs where memory is short
    coverage::CoverageResult cells;
    const coverage::Target reduced = merged_target(1, cells);
    HeatmapInput hm = audit_heatmap(files, reduced, plain_copy(cells.count));
    if (factor_ > 1) {
      hm.title += fmt::format(" (map: least count of {0} x {0} cells)", factor_);
      // The legend states the whole raster's shares, not the reduced map's.
      const double cell = frame_.resolution_m * frame_.resolution_m;
      for (double area : a.metrics.multiplicity_histogram_m2) hm.full_count_histogram.push_back(std::llround(area / cell));
      hm.full_resolution_m = frame_.resolution_m, hm.full_nx = frame_.nx, hm.full_ny = frame_.ny;
    }
    write_coverage_heatmap(out_.path("coverage.png"), hm, out_.path("coverage.map.json"));
  }
  write_coverage_gpkg_if_georeferenced(out_, audit_gpkg(files, nullptr));  // no per-cell result: no holes layer
  std::vector<std::string> notes;
  if (files.view3d) {
    // The reduced cells merged again to the page's budget (two triangles a cell).
    const double budget_cells = static_cast<double>(kTiledView3dTriangles) / 2.0;
    const int k = std::max(1, static_cast<int>(std::ceil(std::sqrt(static_cast<double>(least_.size()) / budget_cells))));
    coverage::CoverageResult cells;
    const coverage::Target merged = merged_target(k, cells);
    cells.camera_seen_area_m2 = a.result.camera_seen_area_m2, cells.camera_unique_area_m2 = a.result.camera_unique_area_m2;
    View3dInput v = audit_view3d(files);
    v.target = &merged, v.result = &cells, v.surface = nullptr;
    for (std::uint32_t n : cells_) v.merged_from_cells += n;
    v.count_area_m2 = &a.metrics.multiplicity_histogram_m2;
    v.max_triangles = kTiledView3dTriangles;
    if (factor_ * k > 1)
      v.merged = fmt::format(
          "tiled audit: cells merged {0} x {0} ({1:.2f} m) as the tiles were traced, each the least count of its cells",
          factor_ * k, merged.resolution_m);
    if (std::string note = write_view3d_html(out_.path("view3d.html"), v); !note.empty()) notes.push_back(note);
  }
  // coverage.json: the whole raster's frame, the totals, and the kept GSDs for its histogram.
  coverage::Target whole;
  whole.x0 = frame_.x0, whole.y0 = frame_.y0, whole.resolution_m = frame_.resolution_m, whole.nx = frame_.nx,
  whole.ny = frame_.ny;
  AuditFiles f = files;
  f.target = &whole;
  AuditContext ctx = audit_context(f);
  ctx.seen_gsd_cm = &a.tiling->seen_gsd_cm;
  ctx.seen_sample_area_m2 = static_cast<float>(frame_.resolution_m * frame_.resolution_m);
  for (const auto& n : notes) ctx.warnings.push_back(n);
  ctx.seconds = seconds_since(files.started);
  write_coverage_json(out_.path("coverage.json"), whole, a.result, a.metrics, ctx);
}

}  // namespace vantage::report
