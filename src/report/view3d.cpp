// The 3D view's surface: decimation, the raster's top surface, and the binary buffer (the page
// around them: view3d_page.cpp).
#include "vantage/report/view3d.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <unordered_map>

#include "vantage/core/error.hpp"

namespace vantage::report {

namespace {

// A face counts as "facing up" (a roof or the ground, which the raster's cells already draw)
// above this normal z: 45°.
constexpr double kUpFacingNz = 0.707;

DecimatedMesh cluster(const geometry::TriangleMesh& mesh, double cell_m) {
  const Aabb3 box = mesh.bounds();
  const Vec3 lo = box.min;
  std::unordered_map<std::uint64_t, std::uint32_t> cluster_of;
  std::vector<std::uint32_t> vertex_cluster(mesh.vertices.size(), UINT32_MAX);
  std::vector<Vec3> sum;
  std::vector<std::uint32_t> members;
  auto key = [&](const Vec3& v) {
    const Vec3 c = ((v - lo) / cell_m).array().floor();
    return (static_cast<std::uint64_t>(c.x()) << 42) ^ (static_cast<std::uint64_t>(c.y()) << 21) ^
           static_cast<std::uint64_t>(c.z());
  };
  DecimatedMesh out;
  out.cell_m = cell_m;
  for (const auto& t : mesh.triangles) {
    std::array<std::uint32_t, 3> c{};
    for (int k = 0; k < 3; ++k) {
      std::uint32_t& vc = vertex_cluster[t[k]];
      if (vc == UINT32_MAX) {
        const auto [it, fresh] = cluster_of.try_emplace(key(mesh.vertices[t[k]]), static_cast<std::uint32_t>(sum.size()));
        if (fresh) sum.push_back(Vec3::Zero()), members.push_back(0);
        vc = it->second;
        sum[vc] += mesh.vertices[t[k]];
        ++members[vc];
      }
      c[k] = vc;
    }
    if (c[0] == c[1] || c[1] == c[2] || c[0] == c[2]) continue;
    out.mesh.triangles.push_back(c);
    out.source_face.push_back(static_cast<std::size_t>(&t - mesh.triangles.data()));
  }
  out.mesh.vertices.resize(sum.size());
  for (std::size_t k = 0; k < sum.size(); ++k) out.mesh.vertices[k] = sum[k] / members[k];
  return out;
}

std::uint16_t capped_count(std::uint32_t c) { return static_cast<std::uint16_t>(std::min<std::uint32_t>(c, 65534)); }

// The faces of `mesh` that do not face up, drawn neutral under a raster's coloured cells.
geometry::TriangleMesh side_faces(const geometry::TriangleMesh& mesh) {
  geometry::TriangleMesh out;
  for (const auto& t : mesh.triangles) {
    const Vec3 &a = mesh.vertices[t[0]], &b = mesh.vertices[t[1]], &c = mesh.vertices[t[2]];
    const Vec3 n = (b - a).cross(c - a);
    const double len = n.norm();
    if (len <= 0.0 || n.z() / len > kUpFacingNz) continue;
    out.add_triangle(a, b, c);
  }
  return out;
}

void append_neutral(View3dSurface& s, const geometry::TriangleMesh& mesh, const View3dLayers* layers) {
  s.mesh.append(mesh);
  s.count.resize(s.mesh.triangles.size(), View3dSurface::kNeutral);
  s.gsd_cm.resize(s.mesh.triangles.size(), std::numeric_limits<float>::infinity());
  if (layers && !layers->revisit_bin.empty()) s.revisit_bin.resize(s.mesh.triangles.size(), View3dSurface::kNeutral);
  if (layers && !layers->recon_q.empty()) s.recon_q.resize(s.mesh.triangles.size(), std::numeric_limits<float>::quiet_NaN());
}

// The worst of a face's (or merged cell's) seen samples, a missing value winning: the longest
// revisit bin (0 = not seen, the worst) and the least q (NaN = under 2 views, the worst).
struct WorstLayers {
  std::vector<std::uint32_t> revisit;  // rank: 0 none yet, b + 1 for bin b ≥ 1, UINT32_MAX for bin 0
  std::vector<float> recon;            // +inf none yet
  std::vector<char> recon_missing;
  WorstLayers(const View3dLayers* l, std::size_t n) {
    if (l && !l->revisit_bin.empty()) revisit.assign(n, 0);
    if (l && !l->recon_q.empty()) recon.assign(n, std::numeric_limits<float>::infinity()), recon_missing.assign(n, 0);
  }
  void add(std::size_t into, const View3dLayers& l, std::size_t s) {
    if (!revisit.empty() && s < l.revisit_bin.size()) {
      const std::uint32_t b = l.revisit_bin[s];
      revisit[into] = std::max(revisit[into], b == 0 ? UINT32_MAX : b + 1);
    }
    if (!recon.empty() && s < l.recon_q.size()) {
      if (std::isfinite(l.recon_q[s])) recon[into] = std::min(recon[into], l.recon_q[s]);
      else recon_missing[into] = 1;
    }
  }
  // Face k of `s` from entry `from` (`seen`: the face is seen at all; else it draws never seen).
  void put(View3dSurface& s, std::size_t from, bool seen) const {
    if (!revisit.empty()) {
      const std::uint32_t r = revisit[from];
      s.revisit_bin.push_back(!seen || r == 0 || r == UINT32_MAX ? 0 : capped_count(r - 1));
    }
    if (!recon.empty())
      s.recon_q.push_back(!seen || recon_missing[from] || !std::isfinite(recon[from]) ? std::numeric_limits<float>::quiet_NaN()
                                                                                      : recon[from]);
  }
};

// The raster's cells merged `f` × `f`: per merged cell the least count (a hole never
// disappears), the worst best-GSD of its seen cells and the mean height.
struct MergedCells {
  int nx = 0, ny = 0;
  double cell_m = 0.0;
  std::vector<std::uint32_t> count, cells;
  std::vector<float> gsd;
  std::vector<double> z;
  WorstLayers layers{nullptr, 0};
};

MergedCells merge_cells(const coverage::Target& t, const coverage::CoverageResult& r, int f, const View3dLayers* layers) {
  MergedCells m;
  m.nx = (t.nx + f - 1) / f, m.ny = (t.ny + f - 1) / f, m.cell_m = t.resolution_m * f;
  const std::size_t n = static_cast<std::size_t>(m.nx) * m.ny;
  m.count.assign(n, UINT32_MAX), m.cells.assign(n, 0), m.gsd.assign(n, 0.0f), m.z.assign(n, 0.0);
  m.layers = WorstLayers(layers, n);
  for (std::size_t s = 0; s < t.size(); ++s) {
    if (t.cell[s] < 0) continue;
    const int i = t.cell[s] % t.nx, j = t.cell[s] / t.nx;
    const std::size_t c = static_cast<std::size_t>(j / f) * m.nx + static_cast<std::size_t>(i / f);
    m.count[c] = std::min(m.count[c], r.count[s]);
    if (layers) m.layers.add(c, *layers, s);
    const float g = s < r.best_gsd_cm.size() ? r.best_gsd_cm[s] : std::numeric_limits<float>::infinity();
    if (std::isfinite(g)) m.gsd[c] = std::max(m.gsd[c], g);
    m.z[c] += t.z[s];
    ++m.cells[c];
  }
  for (std::size_t c = 0; c < n; ++c)
    if (m.cells[c] > 0) m.z[c] /= m.cells[c];
  return m;
}

// The cells as quads. `continuous`: corners shared, at the mean height of the cells around them
// (terrain without buildings: no cracks on slopes); otherwise every cell flat at its own height
// (roofs and the ground beside them stay apart), corners shared only at equal heights.
void add_cells(View3dSurface& s, const coverage::Target& t, const MergedCells& m, bool continuous) {
  auto present = [&](int i, int j) {
    return i >= 0 && j >= 0 && i < m.nx && j < m.ny && m.cells[static_cast<std::size_t>(j) * m.nx + i] > 0;
  };
  struct Corner {
    int i, j;
    double z;
    bool operator==(const Corner&) const = default;
  };
  struct CornerHash {
    std::size_t operator()(const Corner& c) const {
      std::uint64_t z = 0;
      std::memcpy(&z, &c.z, sizeof z);
      return std::hash<std::uint64_t>()((static_cast<std::uint64_t>(static_cast<std::uint32_t>(c.i)) * 0x9E3779B97F4A7C15ull) ^
                                        (static_cast<std::uint64_t>(static_cast<std::uint32_t>(c.j)) << 32) ^ z);
    }
  };
  // Vertex numbers follow the cells' order, whatever the map's: the bytes are the same every run.
  std::unordered_map<Corner, std::uint32_t, CornerHash> corner;
  corner.reserve(static_cast<std::size_t>(m.nx) * m.ny * 2);  // the merged cells', not the raster's
  auto vertex = [&](int ci, int cj, double z_cell) {
    double z = z_cell;
    if (continuous) {
      double sum = 0.0;
      int k = 0;
      for (int dj = -1; dj <= 0; ++dj)
        for (int di = -1; di <= 0; ++di)
          if (present(ci + di, cj + dj)) sum += m.z[static_cast<std::size_t>(cj + dj) * m.nx + (ci + di)], ++k;
      z = sum / k, z_cell = 0.0;
    }
    const auto [it, fresh] = corner.try_emplace({ci, cj, z_cell}, static_cast<std::uint32_t>(s.mesh.vertices.size()));
    // The last merged row and column end at the raster's edge, not a whole merged cell beyond.
    if (fresh)
      s.mesh.vertices.emplace_back(std::min(t.x0 + ci * m.cell_m, t.x0 + t.nx * t.resolution_m),
                                   std::min(t.y0 + cj * m.cell_m, t.y0 + t.ny * t.resolution_m), z);
    return it->second;
  };
  for (int j = 0; j < m.ny; ++j)
    for (int i = 0; i < m.nx; ++i) {
      if (!present(i, j)) continue;
      const std::size_t c = static_cast<std::size_t>(j) * m.nx + i;
      const std::uint32_t a = vertex(i, j, m.z[c]), b = vertex(i + 1, j, m.z[c]), d = vertex(i + 1, j + 1, m.z[c]),
                          e = vertex(i, j + 1, m.z[c]);
      s.mesh.triangles.push_back({a, b, d});
      s.mesh.triangles.push_back({a, d, e});
      const float g = m.count[c] > 0 && m.gsd[c] > 0.0f ? m.gsd[c] : std::numeric_limits<float>::infinity();
      for (int k = 0; k < 2; ++k)
        s.count.push_back(capped_count(m.count[c])), s.gsd_cm.push_back(g), m.layers.put(s, c, m.count[c] > 0);
    }
}

View3dSurface raster_surface(const site::Site& site, const coverage::Target& t, const coverage::CoverageResult& r,
                             std::size_t max_triangles, const View3dLayers* layers) {
  View3dSurface s;
  geometry::TriangleMesh sides = side_faces(site.mesh);
  const std::size_t side_triangles = sides.triangles.size();
  // The facades get at most a quarter of the budget; the cells the rest.
  const std::size_t side_budget = max_triangles / 4;
  std::string side_note;
  if (sides.triangles.size() > side_budget) {
    const std::size_t before = sides.triangles.size();
    DecimatedMesh d = decimate_to_budget(sides, side_budget);
    sides = std::move(d.mesh);
    side_note = fmt::format("; facades {} of {} triangles (vertex clustering on a {:.2f} m grid)", sides.triangles.size(), before,
                            d.cell_m);
  }
  const double cell_budget = static_cast<double>(max_triangles - sides.triangles.size()) / 2.0;
  const int f = std::max(1, static_cast<int>(std::ceil(std::sqrt(static_cast<double>(t.size()) / std::max(1.0, cell_budget)))));
  const MergedCells m = merge_cells(t, r, f, layers);
  add_cells(s, t, m, site.dem.has_value() && sides.triangles.empty());
  s.source_triangles = 2 * t.size() + side_triangles;
  if (f > 1)
    s.decimation = fmt::format("cells merged {0} x {0} ({1:.2f} m), each showing the least count of its cells", f, m.cell_m);
  s.decimation += side_note;
  if (!s.decimation.empty() && s.decimation.front() == ';') s.decimation.erase(0, 2);
  append_neutral(s, sides, layers);
  return s;
}

View3dSurface mesh_surface(const site::Site& site, const coverage::Target& t, const coverage::CoverageResult& r,
                           const coverage::SurfaceMetrics& m, std::size_t max_triangles, const View3dLayers* layers) {
  const std::size_t faces = site.mesh.triangles.size();
  std::vector<float> face_gsd(faces, std::numeric_limits<float>::infinity());
  for (std::size_t s = 0; s < t.size() && s < r.best_gsd_cm.size(); ++s)
    if (t.face[s] < faces) face_gsd[t.face[s]] = std::min(face_gsd[t.face[s]], r.best_gsd_cm[s]);
  WorstLayers worst(layers, faces);
  if (layers)
    for (std::size_t s = 0; s < t.size(); ++s)
      if (t.face[s] < faces && r.count[s] > 0) worst.add(t.face[s], *layers, s);
  View3dSurface s;
  s.source_triangles = faces;
  DecimatedMesh d = decimate_to_budget(site.mesh, max_triangles);
  s.mesh = std::move(d.mesh);
  if (d.cell_m > 0.0)
    s.decimation =
        fmt::format("{} of {} triangles (vertex clustering on a {:.2f} m grid)", s.mesh.triangles.size(), faces, d.cell_m);
  for (std::size_t k = 0; k < s.mesh.triangles.size(); ++k) {
    const std::size_t f = d.source_face[k];
    if (f >= t.faces || f >= m.face_coverage.size()) {
      s.count.push_back(View3dSurface::kNeutral), s.gsd_cm.push_back(std::numeric_limits<float>::infinity());
      if (!worst.revisit.empty()) s.revisit_bin.push_back(View3dSurface::kNeutral);
      if (!worst.recon.empty()) s.recon_q.push_back(std::numeric_limits<float>::quiet_NaN());
      continue;
    }
    const bool seen = m.face_coverage[f] > 0.0f;
    s.count.push_back(seen ? capped_count(std::max<std::uint32_t>(1, m.face_median_count[f])) : 0);
    s.gsd_cm.push_back(seen ? face_gsd[f] : std::numeric_limits<float>::infinity());
    worst.put(s, f, seen);
  }
  return s;
}

void put_u16(std::string& b, std::uint16_t v) {
  b.push_back(static_cast<char>(v & 0xff)), b.push_back(static_cast<char>(v >> 8));
}
void put_u32(std::string& b, std::uint32_t v) {
  for (int k = 0; k < 4; ++k) b.push_back(static_cast<char>((v >> (8 * k)) & 0xff));
}
void align4(std::string& b) {
  while (b.size() % 4) b.push_back('\0');
}

}  // namespace

DecimatedMesh decimate_to_budget(const geometry::TriangleMesh& mesh, std::size_t max_triangles) {
  DecimatedMesh out;
  if (mesh.triangles.size() <= max_triangles) {
    out.mesh = mesh;
    for (std::size_t k = 0; k < mesh.triangles.size(); ++k) out.source_face.push_back(k);
    return out;
  }
  if (max_triangles == 0) throw Error(ErrorCategory::kInternal, "decimate_to_budget: a budget of no triangle");
  // First guess: the cell of a regular triangulation of the mesh's area with the budget's faces.
  double area = 0.0;
  for (const auto& t : mesh.triangles)
    area += 0.5 * geometry::twice_area(mesh.vertices[t[0]], mesh.vertices[t[1]], mesh.vertices[t[2]]);
  double cell = std::max(1e-3, std::sqrt(2.0 * area / static_cast<double>(max_triangles)));
  for (;;) {
    out = cluster(mesh, cell);
    if (out.mesh.triangles.size() <= max_triangles) return out;
    cell *= 1.25;
  }
}

View3dSurface view3d_surface(const site::Site& site, const coverage::Target& target, const coverage::CoverageResult& result,
                             const coverage::SurfaceMetrics* surface, std::size_t max_triangles, const View3dLayers* layers) {
  if (layers && ((!layers->revisit_bin.empty() && layers->revisit_bin.size() != target.size()) ||
                 (!layers->recon_q.empty() && layers->recon_q.size() != target.size())))
    throw Error(ErrorCategory::kInternal, "view3d_surface: one revisit bin and q per sample expected");
  if (result.count.size() != target.size())
    throw Error(ErrorCategory::kInternal, "view3d_surface: one count per sample expected");
  if (target.is_surface()) {
    if (!surface) throw Error(ErrorCategory::kInternal, "view3d_surface: a surface target needs its face metrics");
    return mesh_surface(site, target, result, *surface, max_triangles, layers);
  }
  if (!target.is_raster()) throw Error(ErrorCategory::kInternal, "view3d_surface: a raster or surface target expected");
  return raster_surface(site, target, result, max_triangles, layers);
}

View3dBuffer encode_view3d_surface(const View3dSurface& s) {
  View3dBuffer b;
  b.vertices = s.mesh.vertices.size(), b.faces = s.mesh.triangles.size();
  if (s.count.size() != b.faces || s.gsd_cm.size() != b.faces || (!s.revisit_bin.empty() && s.revisit_bin.size() != b.faces) ||
      (!s.recon_q.empty() && s.recon_q.size() != b.faces))
    throw Error(ErrorCategory::kInternal, "encode_view3d_surface: one count, GSD (and revisit, q) per face expected");
  Vec3 lo = Vec3::Zero(), hi = Vec3::Zero();
  if (b.vertices > 0) {
    lo = hi = s.mesh.vertices.front();
    for (const Vec3& v : s.mesh.vertices) lo = lo.cwiseMin(v), hi = hi.cwiseMax(v);
  }
  b.origin = lo;
  // A flat axis (a plane's z) gets step 0: every vertex at the origin's value.
  for (int k = 0; k < 3; ++k) b.step[k] = hi[k] > lo[k] ? (hi[k] - lo[k]) / 65535.0 : 0.0;
  b.bytes.reserve(b.vertices * 6 + b.faces * 16 + 8);
  for (const Vec3& v : s.mesh.vertices)
    for (int k = 0; k < 3; ++k)
      put_u16(b.bytes,
              b.step[k] > 0.0 ? static_cast<std::uint16_t>(std::clamp(std::lround((v[k] - lo[k]) / b.step[k]), 0L, 65535L)) : 0);
  align4(b.bytes);
  b.index_offset = b.bytes.size();
  for (const auto& t : s.mesh.triangles)
    for (std::uint32_t i : t) put_u32(b.bytes, i);
  b.count_offset = b.bytes.size();
  for (std::uint16_t c : s.count) put_u16(b.bytes, c);
  align4(b.bytes);
  b.gsd_offset = b.bytes.size();
  for (float g : s.gsd_cm)
    put_u16(b.bytes, std::isfinite(g) ? static_cast<std::uint16_t>(std::clamp(std::lround(g * 10.0), 1L, 65534L)) : 0xFFFF);
  align4(b.bytes);
  if (!s.revisit_bin.empty()) {
    b.has_revisit = true, b.revisit_offset = b.bytes.size();
    for (std::uint16_t v : s.revisit_bin) put_u16(b.bytes, v);
    align4(b.bytes);
  }
  if (!s.recon_q.empty()) {
    // The largest q in 65 000 steps (the colour ramp has 256: far finer than it shows).
    float top = 0.0f;
    for (float q : s.recon_q)
      if (std::isfinite(q)) top = std::max(top, q);
    b.has_recon = true, b.recon_offset = b.bytes.size(), b.recon_unit = top > 0.0f ? top / 65000.0 : 1e-3;
    for (float q : s.recon_q)
      put_u16(b.bytes,
              std::isfinite(q) ? static_cast<std::uint16_t>(std::clamp(std::lround(q / b.recon_unit), 0L, 65534L)) : 0xFFFF);
    align4(b.bytes);
  }
  return b;
}

}  // namespace vantage::report
