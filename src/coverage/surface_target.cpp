#include "vantage/coverage/surface_target.hpp"

#include <algorithm>
#include <cmath>

#include "vantage/core/error.hpp"
#include "vantage/core/parallel.hpp"
#include "vantage/core/rng.hpp"
#include "vantage/coverage/sampling.hpp"

namespace vantage::coverage {

namespace {
// |n_z| below cos 60°: walls, steep gables and the undersides of overhangs are facades.
constexpr double kFacadeMaxAbsNz = 0.5;
// A downward face with a surface this close under it is a floor on the ground, never seen.
constexpr double kFloorGapM = 0.1;

// Subdivisions per edge of triangle (a, b, c) for spacing r: m² sub-triangles of area A/m² ≤ r².
std::size_t subdivisions(const Vec3& a, const Vec3& b, const Vec3& c, double r) {
  const double area = 0.5 * geometry::twice_area(a, b, c);
  return std::max<std::size_t>(1, static_cast<std::size_t>(std::ceil(std::sqrt(area) / r - 1e-9)));
}
}  // namespace

const char* surface_class_name(SurfaceClass c) {
  switch (c) {
    case SurfaceClass::kGround: return "ground";
    case SurfaceClass::kRoof: return "roof";
    case SurfaceClass::kFacade: return "facade";
  }
  return "ground";
}

Target build_surface_target(const scene::Scene& scene, const geometry::TriangleMesh& mesh, const SurfaceSamplingOptions& o) {
  const std::size_t nt = mesh.triangles.size();
  std::vector<char> inside(nt, 1);
  parallel_for(nt, 1024, [&](std::size_t t0, std::size_t t1) {
    for (std::size_t t = t0; t < t1; ++t) {
      const auto& tri = mesh.triangles[t];
      const Vec3 &a = mesh.vertices[tri[0]], &b = mesh.vertices[tri[1]], &c = mesh.vertices[tri[2]];
      const Vec3 centroid = (a + b + c) / 3.0;
      if (o.area && !o.area->contains(centroid.head<2>())) inside[t] = 0;
      const Vec3 n = (b - a).cross(c - a).normalized();
      // A floor lying on the ground: facing down onto a surface right under it, or at the bottom
      // of the scene with nothing under it (a building mesh without ground).
      if (n.z() < -kFacadeMaxAbsNz) {
        const auto under = scene.closest_hit(centroid + 1e-3 * n, n);
        if (under ? under->distance < kFloorGapM : centroid.z() - scene.bounds().min.z() < kFloorGapM) inside[t] = 0;
      }
    }
  });
  double area = 0.0;
  for (std::size_t t = 0; t < nt; ++t) {
    const auto& tri = mesh.triangles[t];
    if (inside[t]) area += 0.5 * geometry::twice_area(mesh.vertices[tri[0]], mesh.vertices[tri[1]], mesh.vertices[tri[2]]);
  }
  if (!(area > 0.0)) throw Error(ErrorCategory::kInput, "the area of interest misses the mesh: no triangle lies in it");
  const double r = o.resolution_m > 0.0 ? o.resolution_m : default_resolution(area);
  if (!(r > 0.0) || !std::isfinite(r)) throw_usage_error("`resolution` must be a positive number of metres");
  // Prefix sums of the samples per triangle: every triangle writes its own slots in parallel.
  std::vector<std::size_t> first(nt + 1, 0);
  for (std::size_t t = 0; t < nt; ++t) {
    std::size_t m = 0;
    if (inside[t]) {
      const auto& tri = mesh.triangles[t];
      m = subdivisions(mesh.vertices[tri[0]], mesh.vertices[tri[1]], mesh.vertices[tri[2]], r);
    }
    first[t + 1] = first[t] + m * m;
    if (first[t + 1] > o.max_samples)
      throw_usage_error("`resolution` " + std::to_string(r) + " m gives more than " + std::to_string(o.max_samples) +
                        " surface samples; use a coarser resolution");
  }
  const std::size_t n = first[nt];
  Target tg;
  tg.resolution_m = r;
  tg.faces = nt;
  tg.x.resize(n), tg.y.resize(n), tg.z.resize(n);
  tg.nx_.resize(n), tg.ny_.resize(n), tg.nz_.resize(n);
  tg.area_m2.resize(n), tg.cell.assign(n, -1), tg.face.resize(n), tg.surface_class.resize(n);
  const double ground_z = scene.bounds().min.z();
  parallel_for(nt, 256, [&](std::size_t t0, std::size_t t1) {
    for (std::size_t t = t0; t < t1; ++t) {
      if (first[t + 1] == first[t]) continue;
      const auto& tri = mesh.triangles[t];
      const Vec3 &a = mesh.vertices[tri[0]], &b = mesh.vertices[tri[1]], &c = mesh.vertices[tri[2]];
      const Vec3 cr = (b - a).cross(c - a);
      const Vec3 nrm = cr.normalized();
      const std::size_t m = subdivisions(a, b, c, r);
      const double sub_area = 0.5 * cr.norm() / static_cast<double>(m * m);
      const Vec3 u = (b - a) / static_cast<double>(m), v = (c - a) / static_cast<double>(m);
      Rng rng(mix64(o.seed ^ mix64(t + 1)));  // one stream per triangle: independent of threads
      std::size_t k = first[t];
      // Sub-triangle corners p, p+e1, p+e2: "up" cells (i, j) with i + j < m, and "down" cells
      // (the other half of each rhombus) with i + j < m − 1.
      auto put = [&](const Vec3& p, const Vec3& e1, const Vec3& e2) {
        double s1 = rng.uniform01(), s2 = rng.uniform01();
        if (s1 + s2 > 1.0) s1 = 1.0 - s1, s2 = 1.0 - s2;  // fold the square onto the triangle
        const Vec3 q = p + s1 * e1 + s2 * e2;
        tg.x[k] = q.x(), tg.y[k] = q.y(), tg.z[k] = q.z();
        tg.nx_[k] = static_cast<float>(nrm.x()), tg.ny_[k] = static_cast<float>(nrm.y()), tg.nz_[k] = static_cast<float>(nrm.z());
        tg.area_m2[k] = static_cast<float>(sub_area);
        tg.face[k] = static_cast<std::uint32_t>(t);
        if (std::fabs(nrm.z()) < kFacadeMaxAbsNz) {
          tg.surface_class[k] = SurfaceClass::kFacade;
        } else {
          // The lowest surface under the sample (at least 5 cm below it), else the scene's floor.
          const auto below =
              scene.closest_hit(Vec3(q.x(), q.y(), ground_z - 1.0), Vec3::UnitZ(), q.z() - 0.05 - (ground_z - 1.0));
          const double zg = below ? below->position.z() : ground_z;
          tg.surface_class[k] = q.z() - zg >= o.roof_min_height_m ? SurfaceClass::kRoof : SurfaceClass::kGround;
        }
        ++k;
      };
      for (std::size_t i = 0; i < m; ++i)
        for (std::size_t j = 0; i + j < m; ++j) {
          const Vec3 p = a + static_cast<double>(i) * u + static_cast<double>(j) * v;
          put(p, u, v);
          if (i + j + 1 < m) put(p + u + v, -u, -v);
        }
    }
  });
  return tg;
}

std::vector<std::uint64_t> surface_face_offsets(const Target& t) {
  std::vector<std::uint64_t> off(t.faces + 1, 0);
  for (std::uint32_t f : t.face) ++off[f + 1];
  for (std::size_t f = 0; f < t.faces; ++f) off[f + 1] += off[f];
  return off;
}

std::int64_t surface_sample_of(const std::vector<std::uint64_t>& off, std::uint32_t face, double b1, double b2) {
  if (face + 1 >= off.size()) return -1;
  const std::uint64_t count = off[face + 1] - off[face];
  if (count == 0) return -1;
  const auto m = static_cast<std::int64_t>(std::llround(std::sqrt(static_cast<double>(count))));
  // Stratum (i, j) along the edges a->b, a->c; the "down" half of the rhombus when the fractions
  // sum past 1. Row i holds 2(m - i) - 1 samples and starts at 2mi - i².
  const double u = std::clamp(b1, 0.0, 1.0) * static_cast<double>(m), v = std::clamp(b2, 0.0, 1.0) * static_cast<double>(m);
  std::int64_t i = std::min<std::int64_t>(m - 1, static_cast<std::int64_t>(u));
  std::int64_t j = std::min<std::int64_t>(m - 1 - i, static_cast<std::int64_t>(v));
  const bool down = (u - static_cast<double>(i)) + (v - static_cast<double>(j)) > 1.0 && i + j + 1 < m;
  const std::int64_t k = 2 * m * i - i * i + 2 * j + (down ? 1 : 0);
  return static_cast<std::int64_t>(off[face]) + std::min<std::int64_t>(k, static_cast<std::int64_t>(count) - 1);
}

Target build_site_surface_target(const site::Site& site, std::uint64_t seed) {
  if (site.mesh.triangles.empty())
    throw_usage_error("`target` surface needs a mesh (`mesh` or `obstacles`); a DEM alone is sampled as a raster");
  SurfaceSamplingOptions o;
  if (site.resolution_m) o.resolution_m = *site.resolution_m;
  if (site.area_given) o.area = site.area;
  o.seed = seed;
  return build_surface_target(site.scene, site.mesh, o);
}

}  // namespace vantage::coverage
