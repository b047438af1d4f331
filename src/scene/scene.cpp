// The only file that includes Embree (STYLE.md: dependencies behind walls).
#include "vantage/scene/scene.hpp"

#include <embree3/rtcore.h>

#include <cmath>
#include <cstddef>
#include <limits>
#include <string>

#include "closest_point.hpp"
#include "device_errors.hpp"
#include "vantage/core/budget.hpp"
#include "vantage/core/error.hpp"
#include "vantage/core/parallel.hpp"
#include "vantage/scene/height_field_occluder.hpp"

namespace vantage::scene {

static_assert(sizeof(RayPacket16) == sizeof(RTCRay16), "RayPacket16 must mirror RTCRay16");
static_assert(offsetof(RayPacket16, tfar) == offsetof(RTCRay16, tfar), "RayPacket16 must mirror RTCRay16");
static_assert(offsetof(RayPacket16, flags) == offsetof(RTCRay16, flags), "RayPacket16 must mirror RTCRay16");
static_assert(alignof(RayPacket16) == 64, "rtcOccluded16 needs 64-byte aligned packets");

namespace {
constexpr float kInf = std::numeric_limits<float>::infinity();

const char* error_name(RTCError code) {
  switch (code) {
    case RTC_ERROR_NONE: return "no error";
    case RTC_ERROR_UNKNOWN: return "unknown error";
    case RTC_ERROR_INVALID_ARGUMENT: return "invalid argument";
    case RTC_ERROR_INVALID_OPERATION: return "invalid operation";
    case RTC_ERROR_OUT_OF_MEMORY: return "out of memory";
    case RTC_ERROR_UNSUPPORTED_CPU: return "unsupported CPU";
    case RTC_ERROR_CANCELLED: return "cancelled";
  }
  return "unknown error";
}

// Embree's error function: "<code>: <Embree's message>" into the device's DeviceErrors.
void embree_error(void* user, RTCError code, const char* message) {
  static_cast<detail::DeviceErrors*>(user)->record(std::string(error_name(code)) +
                                                   (message && *message ? std::string(": ") + message : std::string()));
}
}  // namespace

// A DEM tile that became one RTCGrid primitive: (tile_i0, tile_j0) its first sample, w × h samples.
struct GridTile {
  int i0, j0, w, h;
};

// Per Embree geometry id: a mesh (index into meshes) or a DEM grid (index into fields/tiles).
struct GeomInfo {
  bool grid;
  std::size_t index;
};

struct Scene::Impl {
  // Declared before the device, so that it outlives every callback of the device.
  detail::DeviceErrors errors;
  RTCDevice device = nullptr;
  RTCScene scene = nullptr;
  RTCScene mesh_scene = nullptr;               // buildings on terrain: the meshes alone (their geometry shared with `scene`)
  std::vector<geometry::TriangleMesh> meshes;  // double copies: normals, point queries
  std::vector<geometry::HeightField> fields;
  std::vector<GeomInfo> geoms;
  std::vector<std::vector<GridTile>> tiles;  // per field
  std::vector<unsigned> field_geom;          // per field: its grid's geometry id, else its triangles'
  Vec3 origin = Vec3::Zero();
  Aabb3 bounds;
  std::size_t triangles = 0;
  bool committed = false;
  std::unique_ptr<HeightFieldOccluder> occluder;  // scenes with one DEM (pure, or with meshes on it)
  bool pure_dem = false;

  ~Impl() {
    if (scene) rtcReleaseScene(scene);
    if (mesh_scene) rtcReleaseScene(mesh_scene);
    if (device) rtcReleaseDevice(device);
  }

  Vec3 to_input(float x, float y, float z) const { return origin + Vec3(x, y, z); }

  void split_fields();
  void attach_mesh(std::size_t g);
  void attach_grid(std::size_t f);

  // The highest DEM surface under (x, y), evaluated on the height fields themselves: (z, up
  // normal, field index). A vertical ray through a DEM's boundary (its outer edge, the rim of a
  // nodata hole) meets an edge or a vertex exactly, where Embree's edge tests go either way —
  // and the DEM's own cell centres, the audit's default samples, are all vertices. Measured on a
  // 9 × 6 DEM: every boundary vertex missed. This answer does not depend on rounding.
  struct FieldTop {
    double z;
    Vec3 normal;
    std::size_t field;
  };
  std::optional<FieldTop> field_top(double x, double y) const {
    std::optional<FieldTop> best;
    constexpr double kOnLine = 1e-9;  // in cells: a point this close to a cell edge lies on it
    for (std::size_t fi = 0; fi < fields.size(); ++fi) {
      const auto& f = fields[fi];
      const double u = (x - f.x0) / f.dx, v = (y - f.y0) / f.dy;
      if (!(u >= -kOnLine && v >= -kOnLine && u <= f.nx - 1 + kOnLine && v <= f.ny - 1 + kOnLine)) continue;
      const int iu = static_cast<int>(std::floor(u)), jv = static_cast<int>(std::floor(v));
      // On a cell edge the point belongs to the cells on both sides; the first complete one
      // answers (the surface is continuous across shared edges).
      bool found = false;
      for (int j = jv; j >= jv - 1 && !found; --j)
        for (int i = iu; i >= iu - 1 && !found; --i) {
          if (i < 0 || j < 0 || i > f.nx - 2 || j > f.ny - 2) continue;
          const double s = u - i, t = v - j;
          if (s < -kOnLine || t < -kOnLine || s > 1 + kOnLine || t > 1 + kOnLine) continue;
          if (!(f.valid(i, j) && f.valid(i + 1, j) && f.valid(i + 1, j + 1) && f.valid(i, j + 1))) continue;
          const double z00 = f.at(i, j), z10 = f.at(i + 1, j), z11 = f.at(i + 1, j + 1), z01 = f.at(i, j + 1);
          double z;
          Vec3 n;
          if (s + t <= 1.0) {  // triangle v0 v1 v3 of Embree's split (add_cell)
            z = z00 + s * (z10 - z00) + t * (z01 - z00);
            n = Vec3(-(z10 - z00) / f.dx, -(z01 - z00) / f.dy, 1.0);
          } else {  // triangle v2 v3 v1
            z = z11 + (1.0 - s) * (z01 - z11) + (1.0 - t) * (z10 - z11);
            n = Vec3(-(z11 - z01) / f.dx, -(z11 - z10) / f.dy, 1.0);
          }
          if (!best || z > best->z) best = FieldTop{z, n.normalized(), fi};
          found = true;
        }
    }
    return best;
  }
  // A ray hit this much below the DEM surface went through a DEM boundary it should have hit.
  static constexpr double kBelowFieldM = 0.01;

  // Geometric normal: for triangles in double from the stored mesh (Embree's Ng is float and
  // unnormalised); for grids Embree's Ng, which is exact for the quad half it hit.
  Vec3 hit_normal(unsigned geom, unsigned prim, float ngx, float ngy, float ngz) const {
    if (geoms[geom].grid) return Vec3(ngx, ngy, ngz).normalized();
    const auto& m = meshes[geoms[geom].index];
    const auto& t = m.triangles[prim];
    return (m.vertices[t[1]] - m.vertices[t[0]]).cross(m.vertices[t[2]] - m.vertices[t[0]]).normalized();
  }
};

Scene::Scene() : impl_(std::make_unique<Impl>()) {
  impl_->device = rtcNewDevice(nullptr);
  // Without a device there is no error function yet: the error is the thread's last one.
  if (!impl_->device)
    throw Error(ErrorCategory::kInternal,
                std::string("Embree: cannot create device (") + error_name(rtcGetDeviceError(nullptr)) + ")");
  // The Impl never moves (Scene holds it by pointer), so its address is a stable user pointer.
  rtcSetDeviceErrorFunction(impl_->device, embree_error, &impl_->errors);
}
Scene::~Scene() = default;
Scene::Scene(Scene&&) noexcept = default;
Scene& Scene::operator=(Scene&&) noexcept = default;

void Scene::add_mesh(geometry::TriangleMesh mesh) {
  if (impl_->committed) throw Error(ErrorCategory::kInternal, "Scene::add_mesh after commit");
  impl_->bounds.extend(mesh.bounds());
  impl_->triangles += mesh.triangles.size();
  impl_->meshes.push_back(std::move(mesh));
}

void Scene::add_height_field(geometry::HeightField field) {
  if (impl_->committed) throw Error(ErrorCategory::kInternal, "Scene::add_height_field after commit");
  if (field.nx < 2 || field.ny < 2) throw Error(ErrorCategory::kInput, "DEM needs at least 2 x 2 samples");
  impl_->bounds.extend(field.bounds());
  impl_->fields.push_back(std::move(field));
}

namespace {
// Tiles of 64 × 64 cells (65 × 65 samples): large enough that the grid buffer is negligible,
// small enough that a nodata speck turns only a few thousand cells into triangles.
constexpr int kTileCells = 64;

// Embree splits a grid cell (i,j) (i+1,j) (i+1,j+1) (i,j+1) = v0 v1 v2 v3 like a quad, into the
// triangles (v0, v1, v3) and (v2, v3, v1): along the diagonal (i+1,j)–(i,j+1). The triangles of
// nodata tiles and the point query use the same split, so that the surface is one and the same
// whether a tile became a grid or triangles.
void add_cell(geometry::TriangleMesh& m, const Vec3& v0, const Vec3& v1, const Vec3& v2, const Vec3& v3) {
  const auto base = static_cast<std::uint32_t>(m.vertices.size());
  m.vertices.insert(m.vertices.end(), {v0, v1, v2, v3});
  m.triangles.push_back({base, base + 1, base + 3});
  m.triangles.push_back({base + 2, base + 3, base + 1});
}

// Splits a DEM into complete tiles (grid primitives) and triangles for the complete cells of
// tiles that contain nodata.
void split_field(const geometry::HeightField& f, std::vector<GridTile>& full, geometry::TriangleMesh& partial) {
  for (int tj = 0; tj < f.ny - 1; tj += kTileCells)
    for (int ti = 0; ti < f.nx - 1; ti += kTileCells) {
      const int w = std::min(kTileCells, f.nx - 1 - ti) + 1, h = std::min(kTileCells, f.ny - 1 - tj) + 1;
      bool complete = true;
      for (int j = tj; j < tj + h && complete; ++j)
        for (int i = ti; i < ti + w; ++i)
          if (!f.valid(i, j)) {
            complete = false;
            break;
          }
      if (complete) {
        full.push_back({ti, tj, w, h});
        continue;
      }
      for (int j = tj; j < tj + h - 1; ++j)
        for (int i = ti; i < ti + w - 1; ++i)
          if (f.valid(i, j) && f.valid(i + 1, j) && f.valid(i + 1, j + 1) && f.valid(i, j + 1))
            add_cell(partial, f.point(i, j), f.point(i + 1, j), f.point(i + 1, j + 1), f.point(i, j + 1));
    }
}
}  // namespace

// The steps of Scene::commit.

// DEM tiles with nodata become ordinary meshes (appended to `meshes`); complete tiles become
// grids in attach_grid.
void Scene::Impl::split_fields() {
  tiles.resize(fields.size());
  for (std::size_t f = 0; f < fields.size(); ++f) {
    geometry::TriangleMesh partial;
    split_field(fields[f], tiles[f], partial);
    for (const auto& t : tiles[f]) triangles += 2 * static_cast<std::size_t>(t.w - 1) * (t.h - 1);
    field_geom.push_back(0);
    if (!partial.triangles.empty()) {
      triangles += partial.triangles.size();
      field_geom[f] = static_cast<unsigned>(meshes.size());  // meshes are attached first, by index
      meshes.push_back(std::move(partial));
    }
  }
}

// Mesh g as an Embree triangle geometry, in the float frame, with geometry id = its index.
void Scene::Impl::attach_mesh(std::size_t g) {
  const auto& m = meshes[g];
  RTCGeometry geom = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_TRIANGLE);
  auto* v = static_cast<float*>(
      rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, 3 * sizeof(float), m.vertices.size()));
  auto* idx = static_cast<unsigned*>(
      rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, 3 * sizeof(unsigned), m.triangles.size()));
  if (!v || !idx) {
    rtcReleaseGeometry(geom);
    throw Error(ErrorCategory::kInternal, errors.describe("cannot allocate geometry buffers"));
  }
  for (std::size_t i = 0; i < m.vertices.size(); ++i) {
    const Vec3 p = m.vertices[i] - origin;
    v[3 * i] = static_cast<float>(p.x());
    v[3 * i + 1] = static_cast<float>(p.y());
    v[3 * i + 2] = static_cast<float>(p.z());
  }
  for (std::size_t i = 0; i < m.triangles.size(); ++i)
    for (int k = 0; k < 3; ++k) idx[3 * i + k] = m.triangles[i][k];
  rtcCommitGeometry(geom);
  rtcAttachGeometryByID(scene, geom, static_cast<unsigned>(geoms.size()));
  if (mesh_scene) rtcAttachGeometryByID(mesh_scene, geom, static_cast<unsigned>(geoms.size()));
  geoms.push_back({false, g});
  rtcReleaseGeometry(geom);
}

// The complete tiles of field f as one Embree grid geometry over the field's vertex buffer.
void Scene::Impl::attach_grid(std::size_t f) {
  const auto& hf = fields[f];
  if (tiles[f].empty()) return;
  RTCGeometry geom = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_GRID);
  const std::size_t nv = static_cast<std::size_t>(hf.nx) * hf.ny;
  auto* v =
      static_cast<float*>(rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, 3 * sizeof(float), nv));
  auto* g = static_cast<RTCGrid*>(
      rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_GRID, 0, RTC_FORMAT_GRID, sizeof(RTCGrid), tiles[f].size()));
  if (!v || !g) {
    rtcReleaseGeometry(geom);
    throw Error(ErrorCategory::kInternal, errors.describe("cannot allocate DEM buffers"));
  }
  for (int j = 0; j < hf.ny; ++j)
    for (int i = 0; i < hf.nx; ++i) {
      const std::size_t k = static_cast<std::size_t>(j) * hf.nx + i;
      const float z = hf.z[k];
      v[3 * k] = static_cast<float>(hf.x0 + i * hf.dx - origin.x());
      v[3 * k + 1] = static_cast<float>(hf.y0 + j * hf.dy - origin.y());
      // Nodata samples are never referenced by a grid (their tiles became triangles).
      v[3 * k + 2] = std::isnan(z) ? 0.0f : static_cast<float>(z - origin.z());
    }
  for (std::size_t t = 0; t < tiles[f].size(); ++t) {
    const auto& tile = tiles[f][t];
    g[t].startVertexID = static_cast<unsigned>(static_cast<std::size_t>(tile.j0) * hf.nx + tile.i0);
    g[t].stride = static_cast<unsigned>(hf.nx);
    g[t].width = static_cast<unsigned short>(tile.w);
    g[t].height = static_cast<unsigned short>(tile.h);
  }
  rtcCommitGeometry(geom);
  rtcAttachGeometryByID(scene, geom, static_cast<unsigned>(geoms.size()));
  field_geom[f] = static_cast<unsigned>(geoms.size());
  geoms.push_back({true, f});
  rtcReleaseGeometry(geom);
}

void Scene::commit(const Budget& budget) {
  auto& im = *impl_;
  if (im.committed) return;
  if (im.triangles == 0 && im.fields.empty()) throw Error(ErrorCategory::kInput, "scene has no geometry");
  // Origin at the rounded centre of the bounds: floats then hold ±(extent/2) with ~1e-7 relative
  // error, i.e. < 1 mm over a 10 km scene, whatever the absolute coordinates are.
  const Vec3 c = 0.5 * (im.bounds.min + im.bounds.max);
  im.origin = Vec3(std::round(c.x()), std::round(c.y()), std::round(c.z()));
  im.pure_dem = im.meshes.empty() && im.fields.size() == 1;
  const bool terrain = im.fields.size() == 1;  // the walk answers the DEM, pure or under meshes
  im.scene = rtcNewScene(im.device);
  if (terrain && !im.pure_dem) {
    im.mesh_scene = rtcNewScene(im.device);
    rtcSetSceneBuildQuality(im.mesh_scene, RTC_BUILD_QUALITY_HIGH);
  }
  rtcSetSceneBuildQuality(im.scene, RTC_BUILD_QUALITY_HIGH);
  // DEMs are large and regular: the compact layout saves a fifth of the peak memory of a
  // 4000 × 4000 grid (633 → 505 MB added, measured by bench --dem) at the same tracing speed.
  if (!im.fields.empty()) rtcSetSceneFlags(im.scene, RTC_SCENE_FLAG_COMPACT);
  im.split_fields();
  for (std::size_t g = 0; g < im.meshes.size(); ++g) im.attach_mesh(g);
  for (std::size_t f = 0; f < im.fields.size(); ++f) im.attach_grid(f);
  // --max-seconds: Embree asks this between steps of the BVH build; false cancels the build.
  const auto monitor = [](void* b, double) { return !static_cast<const Budget*>(b)->exceeded(); };
  void* const user = const_cast<Budget*>(&budget);  // read only, by the monitor
  rtcSetSceneProgressMonitorFunction(im.scene, monitor, user);
  budget.check("building the scene");
  rtcCommitScene(im.scene);
  if (im.mesh_scene) {
    rtcSetSceneProgressMonitorFunction(im.mesh_scene, monitor, user);
    rtcCommitScene(im.mesh_scene);
  }
  if (rtcGetDeviceError(im.device) != RTC_ERROR_NONE) {
    budget.check("building the scene");  // cancelled by the monitor: the usual message
    throw Error(ErrorCategory::kInternal, im.errors.describe("scene build failed"));
  }
  if (terrain) im.occluder = std::make_unique<HeightFieldOccluder>(im.fields.front(), im.origin);
  im.committed = true;
}

const HeightFieldOccluder* Scene::height_field_occluder() const { return impl_->pure_dem ? impl_->occluder.get() : nullptr; }
const HeightFieldOccluder* Scene::terrain_occluder() const { return impl_->mesh_scene ? impl_->occluder.get() : nullptr; }

const Vec3& Scene::origin() const { return impl_->origin; }
const Aabb3& Scene::bounds() const { return impl_->bounds; }
std::size_t Scene::triangle_count() const { return impl_->triangles; }

bool Scene::occluded(const Vec3& from, const Vec3& to) const {
  const Vec3 o = from - impl_->origin;
  const Vec3 d = to - from;
  const double len = d.norm();
  if (!(len > 0.0)) return false;
  RTCIntersectContext ctx;
  rtcInitIntersectContext(&ctx);
  RTCRay ray;
  ray.org_x = static_cast<float>(o.x());
  ray.org_y = static_cast<float>(o.y());
  ray.org_z = static_cast<float>(o.z());
  ray.dir_x = static_cast<float>(d.x() / len);
  ray.dir_y = static_cast<float>(d.y() / len);
  ray.dir_z = static_cast<float>(d.z() / len);
  ray.tnear = 0.0f;
  ray.tfar = static_cast<float>(len);
  ray.time = 0.0f;
  ray.mask = 0xFFFFFFFFu;
  ray.id = 0;
  ray.flags = 0;
  rtcOccluded1(impl_->scene, &ctx, &ray);
  return ray.tfar == -kInf;
}

std::optional<Hit> Scene::closest_hit(const Vec3& ray_origin, const Vec3& dir, double t_max) const {
  const double len = dir.norm();
  if (!(len > 0.0)) return std::nullopt;
  const Vec3 o = ray_origin - impl_->origin;
  const Vec3 u = dir / len;
  RTCIntersectContext ctx;
  rtcInitIntersectContext(&ctx);
  RTCRayHit rh;
  rh.ray.org_x = static_cast<float>(o.x());
  rh.ray.org_y = static_cast<float>(o.y());
  rh.ray.org_z = static_cast<float>(o.z());
  rh.ray.dir_x = static_cast<float>(u.x());
  rh.ray.dir_y = static_cast<float>(u.y());
  rh.ray.dir_z = static_cast<float>(u.z());
  rh.ray.tnear = 0.0f;
  rh.ray.tfar = std::isfinite(t_max) ? static_cast<float>(t_max * len) : kInf;
  rh.ray.time = 0.0f;
  rh.ray.mask = 0xFFFFFFFFu;
  rh.ray.id = 0;
  rh.ray.flags = 0;
  rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
  rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
  rtcIntersect1(impl_->scene, &ctx, &rh);
  if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) return std::nullopt;
  Hit hit;
  hit.distance = rh.ray.tfar;
  // Position in double from the double origin: the float error is only that of t.
  hit.position = ray_origin + u * static_cast<double>(rh.ray.tfar);
  hit.geometry = rh.hit.geomID;
  hit.primitive = rh.hit.primID;
  Vec3 n = impl_->hit_normal(rh.hit.geomID, rh.hit.primID, rh.hit.Ng_x, rh.hit.Ng_y, rh.hit.Ng_z);
  if (n.dot(u) > 0.0) n = -n;
  hit.normal = n;
  return hit;
}

std::optional<Hit> Scene::top_surface(double x, double y) const {
  const auto& im = *impl_;
  const double top = im.bounds.max.z() + 1.0;
  auto hit = closest_hit(Vec3(x, y, top), Vec3(0, 0, -1));
  if (const auto f = im.field_top(x, y); f && (!hit || hit->position.z() < f->z - Impl::kBelowFieldM)) {
    Hit h;
    h.position = Vec3(x, y, f->z);
    h.normal = f->normal;
    h.distance = top - f->z;
    h.geometry = im.field_geom[f->field];
    return h;
  }
  return hit;
}

void Scene::top_surface_many(std::size_t n, const double* x, const double* y, double* z, float* nx, float* ny, float* nz,
                             const Budget& budget) const {
  const auto& im = *impl_;
  const float top = static_cast<float>(im.bounds.max.z() + 1.0 - im.origin.z());
  constexpr std::size_t kChunk = 4096;
  parallel_for(n, kChunk, [&](std::size_t begin, std::size_t end) {
    budget.check("finding the surface under the samples");  // a clock read per 4096 queries
    RTCIntersectContext ctx;
    rtcInitIntersectContext(&ctx);
    ctx.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;  // parallel vertical rays in raster order
    alignas(64) RTCRayHit16 rh;
    alignas(64) int valid[16];
    for (std::size_t b = begin; b < end; b += 16) {
      const std::size_t m = std::min<std::size_t>(16, end - b);
      for (std::size_t k = 0; k < 16; ++k) {
        valid[k] = k < m ? -1 : 0;
        const std::size_t s = b + (k < m ? k : 0);
        rh.ray.org_x[k] = static_cast<float>(x[s] - im.origin.x());
        rh.ray.org_y[k] = static_cast<float>(y[s] - im.origin.y());
        rh.ray.org_z[k] = top;
        rh.ray.dir_x[k] = 0.0f;
        rh.ray.dir_y[k] = 0.0f;
        rh.ray.dir_z[k] = -1.0f;
        rh.ray.tnear[k] = 0.0f;
        rh.ray.tfar[k] = kInf;
        rh.ray.time[k] = 0.0f;
        rh.ray.mask[k] = 0xFFFFFFFFu;
        rh.ray.id[k] = 0;
        rh.ray.flags[k] = 0;
        rh.hit.geomID[k] = RTC_INVALID_GEOMETRY_ID;
        rh.hit.instID[0][k] = RTC_INVALID_GEOMETRY_ID;
      }
      rtcIntersect16(valid, im.scene, &ctx, &rh);
      for (std::size_t k = 0; k < m; ++k) {
        const std::size_t s = b + k;
        if (!im.fields.empty()) {
          const auto f = im.field_top(x[s], y[s]);
          const bool missed = rh.hit.geomID[k] == RTC_INVALID_GEOMETRY_ID;
          if (f && (missed ||
                    im.origin.z() + static_cast<double>(top) - static_cast<double>(rh.ray.tfar[k]) < f->z - Impl::kBelowFieldM)) {
            z[s] = f->z;
            nx[s] = static_cast<float>(f->normal.x());
            ny[s] = static_cast<float>(f->normal.y());
            nz[s] = static_cast<float>(f->normal.z());
            continue;
          }
        }
        if (rh.hit.geomID[k] == RTC_INVALID_GEOMETRY_ID) {
          z[s] = std::numeric_limits<double>::quiet_NaN();
          nx[s] = ny[s] = 0.0f;
          nz[s] = 1.0f;
          continue;
        }
        z[s] = im.origin.z() + static_cast<double>(top) - static_cast<double>(rh.ray.tfar[k]);
        Vec3 nrm = im.hit_normal(rh.hit.geomID[k], rh.hit.primID[k], rh.hit.Ng_x[k], rh.hit.Ng_y[k], rh.hit.Ng_z[k]);
        if (nrm.z() < 0.0) nrm = -nrm;  // seen from the sky the top surface faces up, whatever its winding
        nx[s] = static_cast<float>(nrm.x());
        ny[s] = static_cast<float>(nrm.y());
        nz[s] = static_cast<float>(nrm.z());
      }
    }
  });
}

namespace {
struct PointQueryData {
  const std::vector<geometry::TriangleMesh>* meshes;
  const std::vector<geometry::HeightField>* fields;
  const std::vector<std::vector<GridTile>>* tiles;
  const std::vector<GeomInfo>* geoms;
  Vec3 origin;
  Vec3 p;  // float frame, double precision
  double best;
};

void consider(PointQueryData* data, RTCPointQueryFunctionArguments* args, const Vec3& a, const Vec3& b, const Vec3& c) {
  const Vec3 q = closest_point_on_triangle(data->p, a, b, c);
  const double d = (q - data->p).norm();
  if (d < data->best) {
    data->best = d;
    args->query->radius = static_cast<float>(d);
  }
}

// Closest point among the cells of one DEM tile that the query sphere can reach.
void grid_point_query(PointQueryData* data, RTCPointQueryFunctionArguments* args, std::size_t field) {
  const auto& f = (*data->fields)[field];
  const auto& tile = (*data->tiles)[field][args->primID];
  const Vec3& o = data->origin;
  const double r = data->best;
  const double px = data->p.x() + o.x(), py = data->p.y() + o.y();
  const int i0 = std::max(tile.i0, static_cast<int>(std::floor((px - r - f.x0) / f.dx)));
  const int i1 = std::min(tile.i0 + tile.w - 2, static_cast<int>(std::floor((px + r - f.x0) / f.dx)));
  const int j0 = std::max(tile.j0, static_cast<int>(std::floor((py - r - f.y0) / f.dy)));
  const int j1 = std::min(tile.j0 + tile.h - 2, static_cast<int>(std::floor((py + r - f.y0) / f.dy)));
  // Cells are culled by their boxes against the best distance so far: a query high above the
  // terrain reaches hundreds of cells, and most are farther than the nearest one found.
  const double qz = data->p.z() + o.z();
  for (int j = j0; j <= j1; ++j) {
    const double ylo = f.y0 + j * f.dy, yhi = ylo + f.dy;
    const double ey = py < ylo ? ylo - py : (py > yhi ? py - yhi : 0.0);
    if (ey >= data->best) continue;
    for (int i = i0; i <= i1; ++i) {
      const double xlo = f.x0 + i * f.dx, xhi = xlo + f.dx;
      const double ex = px < xlo ? xlo - px : (px > xhi ? px - xhi : 0.0);
      const float z00 = f.at(i, j), z10 = f.at(i + 1, j), z11 = f.at(i + 1, j + 1), z01 = f.at(i, j + 1);
      const double zlo = std::min(std::min(z00, z10), std::min(z11, z01)), zhi = std::max(std::max(z00, z10), std::max(z11, z01));
      const double ez = qz < zlo ? zlo - qz : (qz > zhi ? qz - zhi : 0.0);
      if (ex * ex + ey * ey + ez * ez >= data->best * data->best) continue;
      const Vec3 a = f.point(i, j) - o, b = f.point(i + 1, j) - o, c = f.point(i + 1, j + 1) - o, d = f.point(i, j + 1) - o;
      // Embree's split of a grid cell (see add_cell).
      consider(data, args, a, b, d);
      consider(data, args, c, d, b);
    }
  }
}

bool point_query_callback(RTCPointQueryFunctionArguments* args) {
  auto* data = static_cast<PointQueryData*>(args->userPtr);
  const GeomInfo& info = (*data->geoms)[args->geomID];
  const std::size_t index = info.index;
  const double before = data->best;
  if (info.grid) {
    grid_point_query(data, args, index);
  } else {
    const auto& m = (*data->meshes)[index];
    const auto& t = m.triangles[args->primID];
    const Vec3& o = data->origin;
    consider(data, args, m.vertices[t[0]] - o, m.vertices[t[1]] - o, m.vertices[t[2]] - o);
  }
  return data->best < before;  // true shrinks the search radius
}
}  // namespace

double Scene::clearance(const Vec3& p, double max_radius) const {
  const auto& im = *impl_;
  PointQueryData data{&im.meshes, &im.fields, &im.tiles, &im.geoms, im.origin, p - im.origin, max_radius};
  RTCPointQuery q;
  q.x = static_cast<float>(data.p.x());
  q.y = static_cast<float>(data.p.y());
  q.z = static_cast<float>(data.p.z());
  q.time = 0.0f;
  q.radius = static_cast<float>(max_radius);
  RTCPointQueryContext ctx;
  rtcInitPointQueryContext(&ctx);
  rtcPointQuery(im.scene, &q, &ctx, point_query_callback, &data);
  return data.best;
}

void Scene::occluded16(const PacketMask16& mask, RayPacket16& packet, bool coherent) const {
  RTCIntersectContext ctx;
  rtcInitIntersectContext(&ctx);
  if (coherent) ctx.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
  rtcOccluded16(mask.valid, impl_->scene, &ctx, reinterpret_cast<RTCRay16*>(&packet));
}

void Scene::occluded16_meshes(const PacketMask16& mask, RayPacket16& packet, bool coherent) const {
  if (!impl_->mesh_scene) throw Error(ErrorCategory::kInternal, "occluded16_meshes: the scene is not meshes on one DEM");
  RTCIntersectContext ctx;
  rtcInitIntersectContext(&ctx);
  if (coherent) ctx.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
  rtcOccluded16(mask.valid, impl_->mesh_scene, &ctx, reinterpret_cast<RTCRay16*>(&packet));
}

}  // namespace vantage::scene
