#include "vantage/report/tour_files.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <ostream>

#include "vantage/io/atomic_file.hpp"
#include "vantage/report/georaster.hpp"
#include "vantage/report/heatmap.hpp"
#include "vantage/site/plan_source.hpp"

namespace vantage::report {

namespace {

namespace tour = plan::tour;

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// The raster grown by whole cells (outside the area) so that the map shows the whole flown path:
// turns at the edge of the area swing out by up to 2ρ.
coverage::Target padded(const coverage::Target& t, const std::vector<tour::PathPoint>& path, int& pad_x0, int& pad_y0,
                        int& old_nx) {
  double xmin = t.x0, ymin = t.y0, xmax = t.x0 + t.nx * t.resolution_m, ymax = t.y0 + t.ny * t.resolution_m;
  for (const auto& p : path) {
    xmin = std::min(xmin, p.position.x()), xmax = std::max(xmax, p.position.x());
    ymin = std::min(ymin, p.position.y()), ymax = std::max(ymax, p.position.y());
  }
  const double r = t.resolution_m;
  const double margin = 0.02 * std::max(xmax - xmin, ymax - ymin);
  const int left = int(std::ceil((t.x0 - xmin + margin) / r)), bottom = int(std::ceil((t.y0 - ymin + margin) / r));
  const int right = int(std::ceil((xmax + margin - (t.x0 + t.nx * r)) / r));
  const int top = int(std::ceil((ymax + margin - (t.y0 + t.ny * r)) / r));
  coverage::Target g = t;
  g.nx = t.nx + left + right;
  g.ny = t.ny + bottom + top;
  g.x0 = t.x0 - left * r;
  g.y0 = t.y0 - bottom * r;
  g.cell_state.assign(std::size_t(g.nx) * std::size_t(g.ny), coverage::CellState::kOutside);
  g.cell_sample.assign(g.cell_state.size(), -1);
  for (int j = 0; j < t.ny; ++j)
    for (int i = 0; i < t.nx; ++i) {
      const std::size_t from = std::size_t(j) * std::size_t(t.nx) + std::size_t(i);
      const std::size_t to = std::size_t(j + bottom) * std::size_t(g.nx) + std::size_t(i + left);
      g.cell_state[to] = t.cell_state[from];
      g.cell_sample[to] = t.cell_sample[from];
    }
  for (auto& c : g.cell)
    if (c >= 0) c = (c / t.nx + bottom) * g.nx + (c % t.nx + left);
  pad_x0 = left, pad_y0 = bottom, old_nx = t.nx;
  return g;
}

std::vector<MapTrackPiece> track_pieces(const std::vector<tour::PathPoint>& path) {
  std::vector<MapTrackPiece> pieces;
  for (std::size_t k = 0; k < path.size(); ++k) {
    const auto& p = path[k];
    const bool arc = p.on_arc;
    if (pieces.empty() || pieces.back().arc != arc) {
      MapTrackPiece piece;
      piece.arc = arc;
      if (k > 0) piece.points.emplace_back(path[k - 1].position.x(), path[k - 1].position.y());
      pieces.push_back(std::move(piece));
    }
    pieces.back().points.emplace_back(p.position.x(), p.position.y());
  }
  pieces.erase(std::remove_if(pieces.begin(), pieces.end(), [](const MapTrackPiece& m) { return m.points.size() < 2; }),
               pieces.end());
  return pieces;
}

void write_tour_png(const std::string& path, const TourFiles& f, const TourRecord& r) {
  int left = 0, bottom = 0, nx = 0;
  const coverage::Target g = padded(*f.target, *f.path, left, bottom, nx);
  HeatmapInput hm;
  if (f.site->terrain) {
    const std::vector<float> shade = hillshade(*f.target);
    hm.hillshade = std::vector<float>(g.cell_state.size(), 1.0f);
    for (std::size_t c = 0; c < shade.size(); ++c)
      (*hm.hillshade)[(c / std::size_t(nx) + std::size_t(bottom)) * std::size_t(g.nx) + c % std::size_t(nx) +
                      std::size_t(left)] = shade[c];
  }
  hm.target = &g;
  hm.count = f.audit ? f.audit->result.count : std::vector<std::uint32_t>(g.size(), 0);
  for (std::size_t k : f.planned->tour.order) hm.waypoints.push_back((*f.waypoints)[k]);
  hm.track = track_pieces(*f.path);
  std::string cov = r.coverage ? fmt::format(", coverage of the flown path {:.2f} %", 100.0 * *r.coverage) : "";
  hm.title = fmt::format("{} - {} tour: {} waypoints, {:.0f} m, {:.0f} s at {:g} m/s, rho {:g} m, {} sharp turns{}",
                         f.site->label, r.method, r.count, r.length_m, r.flight_time_s, r.speed_mps, r.turn_radius_m,
                         r.sharp_turns, cov);
  write_coverage_heatmap(path, hm);
}

void write_tour_csv(const std::string& path, const std::vector<tour::PathPoint>& pts) {
  io::write_file_atomically(path, [&](std::ostream& out) {
    out << "s,x,y,z,heading_deg,segment,leg\n";
    for (const auto& p : pts)
      out << fmt::format("{:.3f},{:.3f},{:.3f},{:.3f},{:.3f},{},{}\n", p.s, p.position.x(), p.position.y(),
                         p.position.z(), tour::compass_deg(p.theta), p.on_arc ? "arc" : "straight", p.leg);
  });
}

void write_comparison(io::StagedDirectory& out, const std::vector<TourComparisonRow>& rows) {
  io::write_file_atomically(out.path("compare.csv"), [&](std::ostream& o) {
    o << "method,flight_time_s,length_m,straight_m,arc_m,turns,sharp_turns,seconds\n";
    for (const auto& c : rows)
      o << fmt::format("{},{:.1f},{:.1f},{:.1f},{:.1f},{},{},{:.3f}\n", c.method, c.flight_time_s, c.length_m,
                       c.straight_m, c.arc_m, c.turns, c.sharp_turns, c.seconds);
  });
  io::write_file_atomically(out.path("compare.md"), [&](std::ostream& o) { o << comparison_markdown(rows); });
}

TourRecord tour_record(const TourFiles& f) {
  const tour::Tour& t = f.planned->tour;
  const tour::TourMetrics m = tour::tour_metrics(t, f.speed_mps);
  TourRecord r;
  r.method = t.method;
  r.closed = t.closed;
  r.count = t.order.size();
  r.turn_radius_m = t.turn_radius_m;
  r.speed_mps = f.speed_mps;
  r.delta_m = f.params->delta_m;
  r.headings = std::size_t(f.params->headings);
  r.seed = std::size_t(f.params->seed);
  r.length_m = m.length_m;
  r.straight_m = m.straight_m;
  r.arc_m = m.arc_m;
  r.turns = std::size_t(m.turns);
  r.sharp_turns = std::size_t(m.sharp_turns);
  r.flight_time_s = m.flight_time_s;
  r.seconds = f.planned->seconds;
  r.etsp_length_m = f.planned->etsp_length_m;
  if (f.planned->lower_bound_m >= 0.0) r.lower_bound_m = f.planned->lower_bound_m;
  if (f.audit) {
    r.coverage = f.audit->metrics.coverage;
    r.covered_area_m2 = f.audit->metrics.covered_area_m2;
    r.target_area_m2 = f.audit->metrics.target_area_m2;
    r.cameras = f.audit->cameras.size();
    r.along_track_m = f.along_track_m;
    r.unsafe_legs = f.audit->unsafe_legs(f.clearance_m).size();
  }
  r.step_m = f.step_m;
  r.path_points = f.path->size();
  r.order = t.order;
  for (const auto& p : t.poses) {
    r.headings_deg.push_back(tour::compass_deg(p.theta));
    r.passes.emplace_back(p.x, p.y);
  }
  for (const auto& leg : t.legs) r.legs.push_back({tour::to_string(leg.word), leg.length()});
  r.comparison = f.comparison;
  r.inputs = f.site->inputs;
  r.warnings = f.site->warnings;
  r.warnings.insert(r.warnings.end(), f.warnings.begin(), f.warnings.end());
  return r;
}

}  // namespace

TourComparisonRow comparison_row(const tour::PlannedTour& p, double speed) {
  const tour::TourMetrics m = tour::tour_metrics(p.tour, speed);
  TourComparisonRow c;
  c.method = p.tour.method;
  c.length_m = m.length_m;
  c.straight_m = m.straight_m;
  c.arc_m = m.arc_m;
  c.flight_time_s = m.flight_time_s;
  c.seconds = p.seconds;
  c.turns = std::size_t(m.turns);
  c.sharp_turns = std::size_t(m.sharp_turns);
  return c;
}

std::string comparison_markdown(const std::vector<TourComparisonRow>& rows) {
  std::string s = "| method | flight time (s) | length (m) | straight (m) | arcs (m) | turns | sharp turns | compute (s) |\n";
  s += "|---|---:|---:|---:|---:|---:|---:|---:|\n";
  for (const auto& c : rows)
    s += fmt::format("| {} | {:.1f} | {:.1f} | {:.1f} | {:.1f} | {} | {} | {:.3f} |\n", c.method, c.flight_time_s,
                     c.length_m, c.straight_m, c.arc_m, c.turns, c.sharp_turns, c.seconds);
  return s;
}

TourRecord write_tour_files(io::StagedDirectory& out, const TourFiles& f) {
  TourRecord r = tour_record(f);
  write_tour_csv(out.path("tour.csv"), *f.path);
  write_tour_png(out.path("tour.png"), f, r);
  if (!f.comparison.empty()) write_comparison(out, f.comparison);
  if (f.plan_format) {
    std::vector<double> z;
    for (const Vec3& w : *f.waypoints) z.push_back(w.z());
    std::vector<Vec3> pos;
    for (const auto& p : tour::flyable_points(f.planned->tour, z)) pos.push_back(p.position);
    site::write_plan(out.path_for(f.out_plan), *f.plan_format, site::waypoints_at(pos), nullptr, *f.site);
  }
  r.total_seconds = seconds_since(f.started);
  write_tour_json(out.path("tour.json"), r);
  return r;
}

}  // namespace vantage::report
