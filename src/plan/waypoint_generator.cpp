#include "vantage/plan/waypoint_generator.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "vantage/core/error.hpp"

namespace vantage::plan {

namespace {

double highest_sample(const coverage::Target& t) {
  double z = -INFINITY;
  for (double v : t.z) z = std::max(z, v);
  return z;
}

class LatticeGenerator final : public WaypointGenerator {
 public:
  explicit LatticeGenerator(const LatticeParams& p) : params_(p) {}
  std::string_view name() const override { return "lattice"; }

  GeneratedWaypoints generate(const PlanningProblem& problem) const override {
    // Footprints are sized on the highest surface, so that on flat ground the cover is complete
    // and elsewhere it errs towards overlap; occlusion is left to the audit.
    const double top = highest_sample(problem.kernel->target());
    const LatticeResult r = plan_lattice(*problem.area, params_);
    GeneratedWaypoints g;
    for (const Vec2& xy : r.xy) g.positions.emplace_back(xy.x(), xy.y(), top + r.height_m);
    g.bound = static_cast<double>(r.kershner);
    g.bound_kind = "kershner_lower";
    g.numbers = {{"height_m", r.height_m},
                 {"altitude_z_m", top + r.height_m},
                 {"surface_top_z_m", top},
                 {"radius_m", r.radius_m},
                 {"side_m", std::sqrt(3.0) * r.radius_m},
                 {"kershner_bound", static_cast<double>(r.kershner)},
                 {"expected_with_boundary", r.expected},
                 {"trials", static_cast<double>(params_.trials)}};
    for (std::size_t k = 0; k < r.polygons.size(); ++k) {
      const auto& p = r.polygons[k];
      g.texts.emplace_back(
          "polygon_" + std::to_string(k),
          fmt::format("lambda {:.4f} rad, x0 {:.3f}, y0 {:.3f}, ", p.lattice.lambda_rad, p.lattice.x0_m, p.lattice.y0_m) +
              fmt::format("count {:.0f}, kershner {:.0f}, expected {:.2f}", static_cast<double>(p.count),
                          static_cast<double>(p.kershner), p.expected));
    }
    std::string sweep;
    for (const auto& s : r.sweep) sweep += fmt::format("{:.2f}:{:.0f} ", s.height_m, static_cast<double>(s.count));
    if (r.sweep.size() > 1) g.texts.emplace_back("sweep_height_count", sweep);
    if (top != 0.0) g.texts.emplace_back("note", fmt::format("lattice heights are above the highest surface, z {:.2f} m", top));
    return g;
  }

 private:
  LatticeParams params_;
};

class ArtGalleryGenerator final : public WaypointGenerator {
 public:
  explicit ArtGalleryGenerator(const ArtGalleryParams& p) : params_(p) {}
  std::string_view name() const override { return "art-gallery"; }

  GeneratedWaypoints generate(const PlanningProblem& problem) const override {
    ArtGalleryParams p = params_;
    const auto [lowest, highest] = ground_range(problem);
    // The scene is measured from its lowest ground; c is --relief-c (Table 4: 0.2 m) or the
    // relief measured above that ground when it is more (on flat ground at z = 0: the paper's
    // setting exactly).
    p.datum_z_m = lowest;
    p.ground_relief_m = std::max(p.ground_relief_m, highest - lowest);
    const ArtGalleryResult r = plan_art_gallery(*problem.area, *problem.obstacles, p);
    GeneratedWaypoints g;
    std::size_t line11 = 0, line13 = 0, clamped = 0;
    for (const auto& w : r.waypoints) {
      g.positions.push_back(w.position);
      (w.rule == AltitudeRule::kLine11 ? line11 : line13) += 1;
      clamped += w.clamped ? 1 : 0;
    }
    g.bound = static_cast<double>(r.bound);
    g.bound_kind = "algorithm1_upper";
    g.numbers = {{"upper_bound", static_cast<double>(r.bound)},
                 {"ground_relief_c_m", p.ground_relief_m},
                 {"datum_z_m", p.datum_z_m},
                 {"c2_m", p.c2_m},
                 {"waypoints_line11", static_cast<double>(line11)},
                 {"waypoints_line13", static_cast<double>(line13)},
                 {"clamped_to_zmax", static_cast<double>(clamped)}};
    for (std::size_t k = 0; k < r.polygons.size(); ++k) {
      const auto& s = r.polygons[k];
      g.texts.emplace_back("polygon_" + std::to_string(k),
                           "n " + std::to_string(s.n) + ", holes k " + std::to_string(s.k) + ", obstacle vertices " +
                               std::to_string(s.obstacle_vertices) + ", area-hole vertices " +
                               std::to_string(s.area_hole_vertices) + ", copies " + std::to_string(s.copies) + ", triangles " +
                               std::to_string(s.triangles) + ", colour classes " + std::to_string(s.colour_classes[0]) + "/" +
                               std::to_string(s.colour_classes[1]) + "/" + std::to_string(s.colour_classes[2]) +
                               ", roof guards " + std::to_string(s.roof_guards) + ", bound " + std::to_string(s.bound));
    }
    g.warnings = r.warnings;
    return g;
  }

 private:
  // Lowest and highest ground of the target, off the obstacles' footprints (for c). Samples
  // within a cell's half-diagonal of a footprint are left out too: on a wall line the top-surface
  // query may return the roof, which is no ground relief.
  static std::pair<double, double> ground_range(const PlanningProblem& problem) {
    const auto& t = problem.kernel->target();
    const double margin = t.resolution_m * 0.7072;
    struct Box {
      Vec2 lo, hi;
    };
    std::vector<Box> boxes;
    for (const auto& o : *problem.obstacles) {
      Box b{Vec2::Constant(INFINITY), Vec2::Constant(-INFINITY)};
      for (const Vec2& v : o.footprint.outer) b.lo = b.lo.cwiseMin(v), b.hi = b.hi.cwiseMax(v);
      boxes.push_back({b.lo - Vec2::Constant(margin), b.hi + Vec2::Constant(margin)});
    }
    double lo = INFINITY, hi = -INFINITY;
    for (std::size_t s = 0; s < t.size(); ++s) {
      const Vec2 p(t.x[s], t.y[s]);
      bool near_obstacle = false;
      for (std::size_t k = 0; k < boxes.size() && !near_obstacle; ++k) {
        if (p.x() < boxes[k].lo.x() || p.y() < boxes[k].lo.y() || p.x() > boxes[k].hi.x() || p.y() > boxes[k].hi.y()) continue;
        const auto& ring = (*problem.obstacles)[k].footprint.outer;
        near_obstacle = geometry::ring_contains(ring, p);
        for (std::size_t e = 0; e < ring.size() && !near_obstacle; ++e) {
          const Vec2 a = ring[e], b = ring[(e + 1) % ring.size()], ab = b - a;
          const double u = std::clamp((p - a).dot(ab) / std::max(ab.squaredNorm(), 1e-300), 0.0, 1.0);
          near_obstacle = (a + u * ab - p).norm() <= margin;
        }
      }
      if (!near_obstacle) lo = std::min(lo, t.z[s]), hi = std::max(hi, t.z[s]);
    }
    if (!(lo <= hi)) return {0.0, 0.0};  // all samples on obstacles
    return {lo, hi};
  }

  ArtGalleryParams params_;
};

class GreedyGenerator final : public WaypointGenerator {
 public:
  explicit GreedyGenerator(const VantageSetParams& p) : params_(p) {}
  std::string_view name() const override { return "greedy"; }

  GeneratedWaypoints generate(const PlanningProblem& problem) const override {
    const VantageSetResult r = plan_vantage_sets(*problem.kernel, *problem.scene, *problem.area, params_);
    GeneratedWaypoints g;
    g.positions = r.waypoints;
    if (r.candidates.positions.empty())
      throw Error(ErrorCategory::kInput, "greedy: no candidate viewpoint passed the clearance check (" +
                                             std::to_string(r.candidates.rejected_clearance) + " too close to a surface, " +
                                             std::to_string(r.candidates.rejected_no_surface) + " without surface under them)");
    if (r.cover.status == SetCoverStatus::kUnreachable) {
      g.status = GenerationStatus::kTargetUnreachable;
      g.status_message =
          fmt::format(
              "target coverage {:.2f} % not reached: the chosen set covers {:.2f} %, and all {:.0f} candidates "
              "together cover only {:.2f} %",
              100.0 * params_.cover.target_fraction, 100.0 * r.cover.coverage(),
              static_cast<double>(r.candidates.positions.size()), 100.0 * r.cover.reachable_fraction) +
          (r.candidates.spacing_scale > 1.01
               ? fmt::format(" ({:.2f} % of the target is seen by no candidate: to stay within --max-candidates {:.0f} "
                             "the candidate lattice was spread {:.1f} times wider than --candidate-spacing, leaving gaps "
                             "between footprints; raise --max-candidates or --zmax)",
                             100.0 * (1.0 - r.cover.reachable_fraction), static_cast<double>(params_.candidates.max_candidates),
                             r.candidates.spacing_scale)
               : fmt::format(" ({:.2f} % of the target is seen by no candidate: occluded, or out of every footprint; "
                             "try more --heights, a finer --candidate-spacing or a smaller --clearance)",
                             100.0 * (1.0 - r.cover.reachable_fraction)));
    } else if (r.cover.status == SetCoverStatus::kBudget) {
      g.status = GenerationStatus::kBudget;
      g.status_message = "stopped at the waypoint budget";
    }
    g.lists.emplace_back("heights_m", params_.candidates.resolved_heights());
    g.lists.emplace_back("dropped_heights_m", r.candidates.dropped_heights_m);  // left out for --max-candidates
    g.numbers = {{"candidates", static_cast<double>(r.candidates.positions.size())},
                 {"rejected_clearance", static_cast<double>(r.candidates.rejected_clearance)},
                 {"rejected_no_surface", static_cast<double>(r.candidates.rejected_no_surface)},
                 {"spacing_scale", r.candidates.spacing_scale},
                 {"target_coverage", params_.cover.target_fraction},
                 {"planned_coverage", r.cover.coverage()},
                 {"reachable_coverage", r.cover.reachable_fraction},
                 {"visible_pairs", static_cast<double>(r.visible_ids)},
                 {"visible_set_bytes", static_cast<double>(r.visible_set_bytes)},
                 {"gain_evaluations", static_cast<double>(r.cover.gain_evaluations)},
                 {"rays_cast", static_cast<double>(r.rays_cast)},
                 {"trace_seconds", r.trace_seconds},
                 {"cover_seconds", r.cover_seconds},
                 {"separation_c1_m", params_.cover.min_separation_m},
                 {"clearance_c2_m", params_.candidates.clearance_m}};
    return g;
  }

 private:
  VantageSetParams params_;
};

}  // namespace

std::string generation_status_name(GenerationStatus status) {
  switch (status) {
    case GenerationStatus::kComplete: return "complete";
    case GenerationStatus::kTargetUnreachable: return "target_unreachable";
    case GenerationStatus::kBudget: return "budget";
  }
  return "unknown";
}

std::unique_ptr<WaypointGenerator> make_waypoint_generator(std::string_view name, const GeneratorParams& params) {
  if (name == "lattice") return std::make_unique<LatticeGenerator>(params.lattice);
  if (name == "art-gallery") return std::make_unique<ArtGalleryGenerator>(params.art_gallery);
  if (name == "greedy") return std::make_unique<GreedyGenerator>(params.greedy);
  return nullptr;
}

std::vector<std::string> waypoint_generator_names() { return {"lattice", "art-gallery", "greedy"}; }

}  // namespace vantage::plan
