#include "vantage/plan/art_gallery.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cassert>
#include <cmath>
#include <cstdio>
#include <map>
#include <numeric>
#include <utility>

#include "vantage/camera/cone.hpp"
#include "vantage/core/budget.hpp"
#include "vantage/core/error.hpp"
#include "vantage/geometry/triangulation.hpp"
#include "vantage/io/obstacles.hpp"
#include "vantage/optimize/paper_rule.hpp"

namespace vantage::plan {

namespace {

using geometry::PolygonTriangulation;

// A 3-colouring of a triangulated polygon by corners (triangle, corner): a vertex where the
// hole-joining diagonals cut the polygon has several copies, one per fan of triangles between
// cuts, and each copy may take its own colour.
struct Colouring {
  std::vector<std::array<int, 3>> colour;  // per triangle corner
  std::vector<std::uint32_t> copy;         // per corner (3t + c): copy id
  std::vector<std::uint32_t> copy_vertex;  // per copy: its vertex
  std::vector<int> copy_colour;            // per copy
  std::array<std::size_t, 3> classes{0, 0, 0};
};

std::uint32_t find(std::vector<std::uint32_t>& parent, std::uint32_t x) {
  while (parent[x] != x) x = parent[x] = parent[parent[x]];
  return x;
}

int corner_of(const std::array<std::uint32_t, 3>& tri, std::uint32_t v) {
  for (int c = 0; c < 3; ++c)
    if (tri[static_cast<std::size_t>(c)] == v) return c;
  return -1;
}

// `cut[t][k]` marks edges the walk must not cross besides the boundary. The dual graph without
// them is a tree (the cut polygon is simple), so a walk from triangle 0 colours every triangle
// once: each child shares two coloured vertices with its parent and its third vertex takes the
// remaining colour (Fisk's proof of the art gallery theorem).
Colouring three_colour(const PolygonTriangulation& tri, const std::vector<std::array<bool, 3>>& cut) {
  const std::size_t nt = tri.triangles.size();
  Colouring col;
  col.colour.assign(nt, {-1, -1, -1});
  std::vector<std::uint32_t> parent(3 * nt);
  std::iota(parent.begin(), parent.end(), 0u);
  std::vector<std::uint32_t> stack{0};
  col.colour[0] = {0, 1, 2};
  std::size_t visited = 1;
  while (!stack.empty()) {
    const std::uint32_t t = stack.back();
    stack.pop_back();
    for (int k = 0; k < 3; ++k) {
      const std::int32_t u = tri.neighbours[t][static_cast<std::size_t>(k)];
      if (u < 0 || cut[t][static_cast<std::size_t>(k)]) continue;
      const auto uu = static_cast<std::uint32_t>(u);
      const int ca = (k + 1) % 3, cb = (k + 2) % 3;
      const int ia = corner_of(tri.triangles[uu], tri.triangles[t][static_cast<std::size_t>(ca)]);
      const int ib = corner_of(tri.triangles[uu], tri.triangles[t][static_cast<std::size_t>(cb)]);
      parent[find(parent, 3 * uu + static_cast<std::uint32_t>(ia))] = find(parent, 3 * t + static_cast<std::uint32_t>(ca));
      parent[find(parent, 3 * uu + static_cast<std::uint32_t>(ib))] = find(parent, 3 * t + static_cast<std::uint32_t>(cb));
      if (col.colour[uu][0] >= 0) continue;  // the parent: already coloured
      auto& cu = col.colour[uu];
      cu[static_cast<std::size_t>(ia)] = col.colour[t][static_cast<std::size_t>(ca)];
      cu[static_cast<std::size_t>(ib)] = col.colour[t][static_cast<std::size_t>(cb)];
      cu[static_cast<std::size_t>(3 - ia - ib)] = 3 - cu[static_cast<std::size_t>(ia)] - cu[static_cast<std::size_t>(ib)];
      stack.push_back(uu);
      ++visited;
    }
  }
  if (visited != nt) throw Error(ErrorCategory::kInternal, "art gallery: the cut triangulation is not connected");
  col.copy.assign(3 * nt, 0);
  std::map<std::uint32_t, std::uint32_t> copy_of_root;
  for (std::uint32_t c = 0; c < 3 * nt; ++c) {
    const std::uint32_t root = find(parent, c);
    auto [it, fresh] = copy_of_root.emplace(root, static_cast<std::uint32_t>(col.copy_vertex.size()));
    if (fresh) {
      col.copy_vertex.push_back(tri.triangles[c / 3][c % 3]);
      col.copy_colour.push_back(col.colour[c / 3][c % 3]);
      ++col.classes[static_cast<std::size_t>(col.colour[c / 3][c % 3])];
    }
    // Corners of one copy were joined across shared edges, whose colours the walk copied.
    assert(col.copy_colour[it->second] == col.colour[c / 3][c % 3]);
    col.copy[c] = it->second;
  }
  return col;
}

int smallest_class(const Colouring& c) {
  int best = 0;
  for (int k = 1; k < 3; ++k)
    if (c.classes[static_cast<std::size_t>(k)] < c.classes[static_cast<std::size_t>(best)]) best = k;
  return best;
}

// Per vertex guarded with `colour`: the longest side, among the triangles it guards, that ends at
// it (the paper's d_l). A triangle lies in the disc of that radius around its vertex.
std::map<std::uint32_t, double> guards(const PolygonTriangulation& tri, const Colouring& col, int colour) {
  std::map<std::uint32_t, double> reach;
  for (std::size_t t = 0; t < tri.triangles.size(); ++t)
    for (int c = 0; c < 3; ++c) {
      if (col.colour[t][static_cast<std::size_t>(c)] != colour) continue;
      const std::uint32_t v = tri.triangles[t][static_cast<std::size_t>(c)];
      const Vec2& p = tri.vertices[v];
      double d = std::max((tri.vertices[tri.triangles[t][static_cast<std::size_t>((c + 1) % 3)]] - p).norm(),
                          (tri.vertices[tri.triangles[t][static_cast<std::size_t>((c + 2) % 3)]] - p).norm());
      auto [it, fresh] = reach.emplace(v, d);
      if (!fresh) it->second = std::max(it->second, d);
    }
  return reach;
}

// Shortest spanning tree over the rings (Prim) among the triangulation's edges that join two
// different rings: these are diagonals of P, and edges of one triangulation never cross.
std::vector<std::array<bool, 3>> join_holes(const PolygonTriangulation& tri, ArtGalleryPolygonStats& stats,
                                            const Budget& budget) {
  const std::size_t rings = tri.ring_start.size() - 1;
  std::vector<std::array<bool, 3>> cut(tri.triangles.size(), {false, false, false});
  struct Candidate {
    double length;
    std::uint32_t t;
    int k;
  };
  std::vector<Candidate> candidates;
  for (std::uint32_t t = 0; t < tri.triangles.size(); ++t)
    for (int k = 0; k < 3; ++k) {
      const std::int32_t u = tri.neighbours[t][static_cast<std::size_t>(k)];
      if (u < 0 || static_cast<std::uint32_t>(u) < t) continue;  // each interior edge once
      const std::uint32_t a = tri.triangles[t][static_cast<std::size_t>((k + 1) % 3)];
      const std::uint32_t b = tri.triangles[t][static_cast<std::size_t>((k + 2) % 3)];
      if (tri.ring_of(a) != tri.ring_of(b)) candidates.push_back({(tri.vertices[a] - tri.vertices[b]).norm(), t, k});
    }
  std::stable_sort(candidates.begin(), candidates.end(),
                   [](const Candidate& x, const Candidate& y) { return x.length < y.length; });
  std::vector<bool> joined(rings, false);
  joined[0] = true;
  for (std::size_t added = 1; added < rings; ++added) {
    budget.check("the art-gallery hole bridging");  // O(rings x diagonals): many obstacles
    bool found = false;
    for (const Candidate& c : candidates) {
      const std::uint32_t a = tri.triangles[c.t][static_cast<std::size_t>((c.k + 1) % 3)];
      const std::uint32_t b = tri.triangles[c.t][static_cast<std::size_t>((c.k + 2) % 3)];
      const std::uint32_t ra = tri.ring_of(a), rb = tri.ring_of(b);
      if (joined[ra] == joined[rb]) continue;
      joined[ra] = joined[rb] = true;
      cut[c.t][static_cast<std::size_t>(c.k)] = true;
      const auto u = static_cast<std::uint32_t>(tri.neighbours[c.t][static_cast<std::size_t>(c.k)]);
      for (int m = 0; m < 3; ++m)
        if (tri.neighbours[u][static_cast<std::size_t>(m)] == static_cast<std::int32_t>(c.t))
          cut[u][static_cast<std::size_t>(m)] = true;
      stats.diagonals.push_back({tri.vertices[a], tri.vertices[b]});
      found = true;
      break;
    }
    if (!found) throw Error(ErrorCategory::kInternal, "art gallery: a hole has no diagonal to the rest of the polygon");
  }
  return cut;
}

double max_distance(const Vec2& p, const geometry::Ring& ring) {
  double d = 0.0;
  for (const Vec2& v : ring) d = std::max(d, (v - p).norm());
  return d;
}

struct Guard {
  double z = 0.0;
  AltitudeRule rule = AltitudeRule::kLine11;
  double reach = 0.0;
};

// Line 11: a ground vertex sees its triangles once the cone reaches d_l over ground at most c
// high. The rule itself is optimize::paper_rule_altitude, shared with optimize's baseline.
Guard ground_guard(double d_l, const ArtGalleryParams& params, const camera::ConeCamera& cone) {
  optimize::PaperRuleInputs in;
  in.d_l_m = d_l;
  in.relief_c_m = params.ground_relief_m;
  in.zmin_z_m = params.zmin_m;
  in.c2_m = params.c2_m;
  Guard g;
  g.rule = AltitudeRule::kLine11;
  g.reach = d_l;
  g.z = optimize::paper_rule_altitude(in, cone).z_m;
  return g;
}

// Line 13: over an obstacle's corner (of its footprint or its roof) the camera clears its top b
// by c2 and reaches d̂ = max{d_e, d_l}, d_e to the farthest corner of the top face.
Guard obstacle_guard(const Vec2& corner, double d_l, const geometry::Prism& obstacle, const ArtGalleryParams& params,
                     const camera::ConeCamera& cone) {
  optimize::PaperRuleInputs in;
  in.d_l_m = d_l;
  in.relief_c_m = params.ground_relief_m;
  in.zmin_z_m = params.zmin_m;
  in.c2_m = params.c2_m;
  in.obstacles.push_back({obstacle.top_z_m() - params.datum_z_m, max_distance(corner, obstacle.footprint.outer), false});
  const optimize::PaperRuleAltitude a = optimize::paper_rule_altitude(in, cone);
  Guard g;
  g.rule = a.line == 11 ? AltitudeRule::kLine11 : AltitudeRule::kLine13;
  g.reach = a.line == 11 ? d_l : a.d_hat_m;
  g.z = a.z_m;
  return g;
}

// Waypoints keyed by XY: a roof corner and the footprint corner under it are one position, which
// keeps the higher of their altitudes.
class GuardSet {
 public:
  void place(const Vec2& xy, const Guard& g) {
    auto [it, fresh] = placed_.emplace(std::make_pair(xy.x(), xy.y()), g);
    if (!fresh && g.z > it->second.z) it->second = g;
  }
  const std::map<std::pair<double, double>, Guard>& placed() const { return placed_; }

 private:
  std::map<std::pair<double, double>, Guard> placed_;
};

// Algorithm 1 wants every obstacle strictly inside the area, without courtyards, with a height.
void check_obstacles(const geometry::MultiPolygon& area, const std::vector<geometry::Prism>& obstacles) {
  const auto problems = io::check_obstacles_in_area(obstacles, area);
  if (!problems.empty())
    throw Error(ErrorCategory::kInput,
                "art-gallery needs every obstacle strictly inside the area: " + problems.front() +
                    (problems.size() > 1 ? " (and " + std::to_string(problems.size() - 1) + " more)" : ""));
  for (const auto& o : obstacles) {
    if (!o.footprint.holes.empty())
      throw Error(ErrorCategory::kInput, o.source + ": art-gallery takes footprints without courtyards (holes)");
    if (!(o.height_m > 0.0)) throw Error(ErrorCategory::kInput, o.source + ": height must be positive");
  }
}

// P = G minus the footprints of the obstacles inside G: the area's own holes first, then one
// hole per obstacle; `hole_obstacle[h]` is the obstacle of hole h (nullptr for the area's own).
struct FreeSpace {
  geometry::Polygon polygon;
  std::vector<const geometry::Prism*> hole_obstacle;
};

FreeSpace free_space(const geometry::MultiPolygon& area, std::size_t p, const std::vector<geometry::Prism>& obstacles) {
  FreeSpace fs;
  fs.polygon.outer = area.polygons[p].outer;
  fs.polygon.holes = area.polygons[p].holes;
  fs.hole_obstacle.assign(fs.polygon.holes.size(), nullptr);
  for (const auto& o : obstacles)
    if (io::containing_polygon(o, area) == static_cast<int>(p)) {
      fs.polygon.holes.push_back(o.footprint.outer);
      fs.hole_obstacle.push_back(&o);
    }
  return fs;
}

// Step I, lines 2–3 and 5–6, and Step II for the ground component: triangulate P, join its holes
// by diagonals of that triangulation, colour the cut polygon and guard its smallest class.
// Returns the size of that class.
std::size_t guard_ground(const FreeSpace& fs, const ArtGalleryParams& params, const camera::ConeCamera& cone,
                         ArtGalleryPolygonStats& stats, GuardSet& guards_out) {
  const PolygonTriangulation tri = geometry::triangulate_polygon(fs.polygon);
  stats.triangles = tri.triangles.size();
  const auto cut = join_holes(tri, stats, params.budget);
  const Colouring col = three_colour(tri, cut);
  stats.copies = col.copy_vertex.size();
  stats.colour_classes = col.classes;
  assert(stats.copies == tri.vertices.size() + 2 * stats.k);
  const int colour = smallest_class(col);
  for (const auto& [v, d_l] : guards(tri, col, colour)) {
    const std::uint32_t ring = tri.ring_of(v);
    const geometry::Prism* obstacle = ring == 0 ? nullptr : fs.hole_obstacle[ring - 1];
    guards_out.place(tri.vertices[v],
                     obstacle ? obstacle_guard(tri.vertices[v], d_l, *obstacle, params, cone) : ground_guard(d_l, params, cone));
  }
  return col.classes[static_cast<std::size_t>(colour)];
}

// Line 4: the enlargement by the top faces E_i. A prism's top face is its footprint at the top
// height: triangulated on its own n_i vertices and coloured as one more component.
void guard_roof(const geometry::Prism& o, const ArtGalleryParams& params, const camera::ConeCamera& cone,
                ArtGalleryPolygonStats& stats, GuardSet& guards_out) {
  const PolygonTriangulation roof = geometry::triangulate_polygon(geometry::Polygon{o.footprint.outer, {}});
  const Colouring rc = three_colour(roof, std::vector<std::array<bool, 3>>(roof.triangles.size(), {false, false, false}));
  const int rcol = smallest_class(rc);
  stats.roof_guards += rc.classes[static_cast<std::size_t>(rcol)];
  for (const auto& [v, d_l] : guards(roof, rc, rcol))
    guards_out.place(roof.vertices[v], obstacle_guard(roof.vertices[v], d_l, o, params, cone));
}

// Algorithm 1 for one polygon of the area with the obstacles inside it.
ArtGalleryPolygonStats guard_polygon(const geometry::MultiPolygon& area, std::size_t p,
                                     const std::vector<geometry::Prism>& obstacles, const ArtGalleryParams& params,
                                     const camera::ConeCamera& cone, GuardSet& guards_out) {
  const FreeSpace fs = free_space(area, p, obstacles);
  ArtGalleryPolygonStats stats;
  stats.n = area.polygons[p].outer.size();
  stats.k = fs.polygon.holes.size();
  for (std::size_t h = 0; h < fs.polygon.holes.size(); ++h)
    (fs.hole_obstacle[h] ? stats.obstacle_vertices : stats.area_hole_vertices) += fs.polygon.holes[h].size();
  [[maybe_unused]] const std::size_t ground_guards = guard_ground(fs, params, cone, stats, guards_out);
  for (const geometry::Prism* o : fs.hole_obstacle)
    if (o) guard_roof(*o, params, cone, stats, guards_out);
  stats.bound = (stats.n + 2 * stats.obstacle_vertices + stats.area_hole_vertices + 2 * stats.k) / 3;
  assert(ground_guards + stats.roof_guards <= stats.bound);
  return stats;
}

// Step II's loop runs while z_i ≤ Zmax: an altitude beyond it is clamped and reported, since the
// cone then may not reach the whole fan of that vertex.
void emit_waypoints(const GuardSet& guards_in, const ArtGalleryParams& params, ArtGalleryResult& result) {
  for (const auto& [xy, g] : guards_in.placed()) {
    ArtGalleryWaypoint w;
    w.position = Vec3(xy.first, xy.second, params.datum_z_m + std::min(g.z, params.zmax_m));
    w.rule = g.rule;
    w.reach_m = g.reach;
    w.clamped = g.z > params.zmax_m;
    if (w.clamped) {
      result.warnings.push_back(
          fmt::format("waypoint at ({:.2f}, {:.2f}) needs z {:.2f} m > zmax {:.2f} m; clamped, so it may not "
                      "see its whole fan",
                      xy.first, xy.second, params.datum_z_m + g.z, params.datum_z_m + params.zmax_m));
    }
    result.waypoints.push_back(w);
  }
}

}  // namespace

void ArtGalleryParams::validate() const {
  camera::ConeCamera{fov_deg}.validate();
  if (!(zmin_m > 0.0) || !(zmax_m > zmin_m) || !std::isfinite(zmax_m))
    throw_usage_error("`zmin` and `zmax` must satisfy 0 < zmin < zmax (the paper's constraint (2))");
  if (!(c2_m >= 0.0) || !std::isfinite(c2_m)) throw_usage_error("`clearance` must be 0 or positive metres");
  if (!(ground_relief_m >= 0.0) || !std::isfinite(ground_relief_m)) throw_usage_error("`relief_c` must be 0 or positive metres");
  if (!std::isfinite(datum_z_m)) throw_usage_error("the ground datum must be finite");
}

ArtGalleryResult plan_art_gallery(const geometry::MultiPolygon& area, const std::vector<geometry::Prism>& obstacles,
                                  const ArtGalleryParams& params) {
  params.validate();
  if (area.empty()) throw_usage_error("the area of interest is empty");
  check_obstacles(area, obstacles);
  const camera::ConeCamera cone{params.fov_deg};
  ArtGalleryResult result;
  GuardSet guard_set;
  for (std::size_t p = 0; p < area.polygons.size(); ++p) {
    result.polygons.push_back(guard_polygon(area, p, obstacles, params, cone, guard_set));
    result.bound += result.polygons.back().bound;
  }
  emit_waypoints(guard_set, params, result);
  return result;
}

}  // namespace vantage::plan
