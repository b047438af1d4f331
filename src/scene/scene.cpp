// The only file that includes Embree (STYLE.md: dependencies behind walls).
#include "vantage/scene/scene.hpp"

#include <embree3/rtcore.h>

#include <cmath>
#include <cstddef>
#include <limits>

#include "closest_point.hpp"
#include "vantage/core/error.hpp"
#include "vantage/core/parallel.hpp"

namespace vantage::scene {

static_assert(sizeof(RayPacket16) == sizeof(RTCRay16), "RayPacket16 must mirror RTCRay16");
static_assert(offsetof(RayPacket16, tfar) == offsetof(RTCRay16, tfar), "RayPacket16 must mirror RTCRay16");
static_assert(offsetof(RayPacket16, flags) == offsetof(RTCRay16, flags), "RayPacket16 must mirror RTCRay16");
static_assert(alignof(RayPacket16) == 64, "rtcOccluded16 needs 64-byte aligned packets");

namespace {
constexpr float kInf = std::numeric_limits<float>::infinity();

void embree_error(void*, RTCError code, const char* message) {
  // Errors surface at commit/query time; keep the last message for the exception text.
  (void)code;
  (void)message;
}
}  // namespace

struct Scene::Impl {
  RTCDevice device = nullptr;
  RTCScene scene = nullptr;
  std::vector<geometry::TriangleMesh> meshes;  // double copies: normals, point queries
  Vec3 origin = Vec3::Zero();
  Aabb3 bounds;
  std::size_t triangles = 0;
  bool committed = false;

  ~Impl() {
    if (scene) rtcReleaseScene(scene);
    if (device) rtcReleaseDevice(device);
  }

  Vec3 to_input(float x, float y, float z) const { return origin + Vec3(x, y, z); }

  // Geometric normal in double from the stored triangle (Embree's Ng is float and unnormalised).
  Vec3 triangle_normal(unsigned geom, unsigned prim) const {
    const auto& m = meshes[geom];
    const auto& t = m.triangles[prim];
    return (m.vertices[t[1]] - m.vertices[t[0]]).cross(m.vertices[t[2]] - m.vertices[t[0]]).normalized();
  }
};

Scene::Scene() : impl_(std::make_unique<Impl>()) {
  impl_->device = rtcNewDevice(nullptr);
  if (!impl_->device) throw Error(ErrorCategory::kInternal, "Embree: cannot create device");
  rtcSetDeviceErrorFunction(impl_->device, embree_error, nullptr);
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

void Scene::commit() {
  auto& im = *impl_;
  if (im.committed) return;
  if (im.triangles == 0) throw Error(ErrorCategory::kInput, "scene has no geometry");
  // Origin at the rounded centre of the bounds: floats then hold ±(extent/2) with ~1e-7 relative
  // error, i.e. < 1 mm over a 10 km scene, whatever the absolute coordinates are.
  const Vec3 c = 0.5 * (im.bounds.min + im.bounds.max);
  im.origin = Vec3(std::round(c.x()), std::round(c.y()), std::round(c.z()));
  im.scene = rtcNewScene(im.device);
  rtcSetSceneBuildQuality(im.scene, RTC_BUILD_QUALITY_HIGH);
  for (std::size_t g = 0; g < im.meshes.size(); ++g) {
    const auto& m = im.meshes[g];
    RTCGeometry geom = rtcNewGeometry(im.device, RTC_GEOMETRY_TYPE_TRIANGLE);
    auto* v = static_cast<float*>(rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
                                                          3 * sizeof(float), m.vertices.size()));
    auto* idx = static_cast<unsigned*>(rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                                                               3 * sizeof(unsigned), m.triangles.size()));
    if (!v || !idx) throw Error(ErrorCategory::kInternal, "Embree: out of memory for geometry buffers");
    for (std::size_t i = 0; i < m.vertices.size(); ++i) {
      const Vec3 p = m.vertices[i] - im.origin;
      v[3 * i] = static_cast<float>(p.x());
      v[3 * i + 1] = static_cast<float>(p.y());
      v[3 * i + 2] = static_cast<float>(p.z());
    }
    for (std::size_t i = 0; i < m.triangles.size(); ++i)
      for (int k = 0; k < 3; ++k) idx[3 * i + k] = m.triangles[i][k];
    rtcCommitGeometry(geom);
    rtcAttachGeometryByID(im.scene, geom, static_cast<unsigned>(g));
    rtcReleaseGeometry(geom);
  }
  rtcCommitScene(im.scene);
  if (rtcGetDeviceError(im.device) != RTC_ERROR_NONE)
    throw Error(ErrorCategory::kInternal, "Embree: scene build failed (out of memory?)");
  im.committed = true;
}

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
  Vec3 n = impl_->triangle_normal(rh.hit.geomID, rh.hit.primID);
  if (n.dot(u) > 0.0) n = -n;
  hit.normal = n;
  return hit;
}

std::optional<Hit> Scene::top_surface(double x, double y) const {
  const double top = impl_->bounds.max.z() + 1.0;
  auto hit = closest_hit(Vec3(x, y, top), Vec3(0, 0, -1));
  return hit;
}

void Scene::top_surface_many(std::size_t n, const double* x, const double* y, double* z, float* nx, float* ny,
                             float* nz) const {
  const auto& im = *impl_;
  const float top = static_cast<float>(im.bounds.max.z() + 1.0 - im.origin.z());
  constexpr std::size_t kChunk = 4096;
  parallel_for(n, kChunk, [&](std::size_t begin, std::size_t end) {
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
        if (rh.hit.geomID[k] == RTC_INVALID_GEOMETRY_ID) {
          z[s] = std::numeric_limits<double>::quiet_NaN();
          nx[s] = ny[s] = 0.0f;
          nz[s] = 1.0f;
          continue;
        }
        z[s] = im.origin.z() + static_cast<double>(top) - static_cast<double>(rh.ray.tfar[k]);
        Vec3 nrm = im.triangle_normal(rh.hit.geomID[k], rh.hit.primID[k]);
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
  Vec3 origin;
  Vec3 p;  // float frame, double precision
  double best;
};

bool point_query_callback(RTCPointQueryFunctionArguments* args) {
  auto* data = static_cast<PointQueryData*>(args->userPtr);
  const auto& m = (*data->meshes)[args->geomID];
  const auto& t = m.triangles[args->primID];
  const Vec3& o = data->origin;
  const Vec3 q = closest_point_on_triangle(data->p, m.vertices[t[0]] - o, m.vertices[t[1]] - o, m.vertices[t[2]] - o);
  const double d = (q - data->p).norm();
  if (d < data->best) {
    data->best = d;
    args->query->radius = static_cast<float>(d);
    return true;  // shrinks the search radius
  }
  return false;
}
}  // namespace

double Scene::clearance(const Vec3& p, double max_radius) const {
  const auto& im = *impl_;
  PointQueryData data{&im.meshes, im.origin, p - im.origin, max_radius};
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

}  // namespace vantage::scene
