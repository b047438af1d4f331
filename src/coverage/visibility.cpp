#include "vantage/coverage/visibility.hpp"

#include <algorithm>
#include <atomic>
#include <bit>
#include <cmath>
#include <limits>
#include <memory>
#include <mutex>
#include <type_traits>

#include "vantage/core/aligned_vector.hpp"
#include "vantage/core/budget.hpp"
#include "vantage/core/error.hpp"
#include "vantage/core/exact_sum.hpp"
#include "vantage/core/parallel.hpp"
#include "vantage/core/sort_ids.hpp"
#include "vantage/scene/height_field_occluder.hpp"

namespace vantage::coverage {

namespace {
constexpr float kInf = std::numeric_limits<float>::infinity();
// Ray origins are lifted off the surface along the normal so that a sample does not occlude
// itself: 1 cm is far above float rounding (≈ 2 mm at 20 km from the scene origin) and far
// below any sampling resolution we use.
constexpr float kSurfaceOffsetM = 0.01f;
// Buckets of 4×4 samples: one bucket fills one 16-ray packet (STYLE.md: 4×4 tiles).
constexpr int kBucketCells = 4;
// Blocks of 16×16 buckets (64×64 cells) are the parallel work items of accumulate().
constexpr int kBlockBuckets = 16;

// Lane k of the packet: the occlusion ray from the sample lifted along its normal to the camera
// (c). Inlined into each clone of the cull loops, so they still vectorise.
__attribute__((always_inline)) inline void put_ray(scene::RayPacket16* __restrict packet, int k, float cx, float cy, float cz,
                                                   float gx, float gy, float gz, float nx, float ny, float nz) {
  const float ox = gx + kSurfaceOffsetM * nx, oy = gy + kSurfaceOffsetM * ny, oz = gz + kSurfaceOffsetM * nz;
  packet->org_x[k] = ox;
  packet->org_y[k] = oy;
  packet->org_z[k] = oz;
  packet->dir_x[k] = cx - ox;
  packet->dir_y[k] = cy - oy;
  packet->dir_z[k] = cz - oz;
}

// What cull16 needs of a camera and the culling constants.
struct CullParams {
  float cx, cy, cz, tan2, range2, cos2_inc;
  int no_incidence_limit;
};

// Criteria 1, 2 and 4 for lane k of a cone camera, and the lane's occlusion ray from the lifted
// sample to the camera (tfar = 1 in units of dir). Returns 1 when the lane is to be traced and
// adds the lane to `in_cone` when it is in the cone. Inlined into the cull loops below.
__attribute__((always_inline)) inline int cone_lane(const CullParams& c, int k, const float* __restrict gx,
                                                    const float* __restrict gy, const float* __restrict gz,
                                                    const float* __restrict nx, const float* __restrict ny,
                                                    const float* __restrict nz, const std::int32_t* __restrict gv,
                                                    std::int32_t* __restrict valid, float* __restrict d2,
                                                    scene::RayPacket16* __restrict packet, int& in_cone) {
  const float dx = c.cx - gx[k], dy = c.cy - gy[k], dz = c.cz - gz[k];
  const float rh2 = dx * dx + dy * dy;
  const float dd = rh2 + dz * dz;
  const float dot = nx[k] * dx + ny[k] * dy + nz[k] * dz;
  const int cone = (gv[k] != 0) & (dz > 0.0f) & (rh2 <= dz * dz * c.tan2);  // 1. eq. 6
  const int ok = cone & (dot > 0.0f) & (dd <= c.range2) &                   // 2., 4.
                 (c.no_incidence_limit | (dot * dot >= c.cos2_inc * dd));   // 2. grazing
  in_cone += cone;
  valid[k] = -ok;
  d2[k] = dd;
  put_ray(packet, k, c.cx, c.cy, c.cz, gx[k], gy[k], gz[k], nx[k], ny[k], nz[k]);  // 3.
  return ok;
}

// The four criteria for one 16-slot group, branch-free, and the packet of occlusion rays from the
// lifted samples to the camera. Compiled for AVX-512, AVX2 and the baseline and chosen at load
// time: this loop is the kernel's whole overhead over Embree, and 16 lanes fill one AVX-512
// register (it must stay vectorised: see the compile options of this file in CMakeLists.txt).
// Returns the lanes in the cone in the low 16 bits and the lanes to trace above them.
__attribute__((target_clones("avx512f", "avx2", "default"))) std::uint32_t cull16(
    const CullParams& c, const float* __restrict gx, const float* __restrict gy, const float* __restrict gz,
    const float* __restrict nx, const float* __restrict ny, const float* __restrict nz, const std::int32_t* __restrict gv,
    std::int32_t* __restrict valid, float* __restrict d2, scene::RayPacket16* __restrict packet) {
  int in_cone = 0, any = 0;
  for (int k = 0; k < 16; ++k) any += cone_lane(c, k, gx, gy, gz, nx, ny, nz, gv, valid, d2, packet, in_cone);
  return static_cast<std::uint32_t>(in_cone) | (static_cast<std::uint32_t>(any) << 16);
}

// cull16 on a walked DEM, with the quick terrain test: `slope` bounds the terrain's slope around
// the bucket and the camera (HeightFieldOccluder::slope_bound_box): a lane whose lifted sample
// is above the DEM (slot_valid > 0) and whose ray rises faster than that cannot meet the
// terrain, with no walk (the Lipschitz argument of the occluder's slope skips; the bound's 1e-6
// relative margin covers this float arithmetic). `trace` gets the lanes whose terrain test is
// still open; bit 31 of the result says whether there is any. Meshes alone do without it: there
// it would only cost (a square root per lane).
__attribute__((target_clones("avx512f", "avx2", "default"))) std::uint32_t cull16_terrain(
    const CullParams& c, const float* __restrict gx, const float* __restrict gy, const float* __restrict gz,
    const float* __restrict nx, const float* __restrict ny, const float* __restrict nz, const std::int32_t* __restrict gv,
    std::int32_t* __restrict valid, float* __restrict d2, scene::RayPacket16* __restrict packet, float slope,
    std::int32_t* __restrict trace) {
  int in_cone = 0, any = 0, to_trace = 0;
  for (int k = 0; k < 16; ++k) {
    const int ok = cone_lane(c, k, gx, gy, gz, nx, ny, nz, gv, valid, d2, packet, in_cone);
    any += ok;
    const float rx = packet->dir_x[k], ry = packet->dir_y[k], rz = packet->dir_z[k];
    const int clear = (gv[k] > 0) & (rz > slope * std::sqrt(rx * rx + ry * ry));
    const int walk = ok & (clear ^ 1);
    trace[k] = -walk;
    to_trace += walk;
  }
  return static_cast<std::uint32_t>(in_cone) | (static_cast<std::uint32_t>(any) << 16) |
         (static_cast<std::uint32_t>(to_trace != 0) << 31);
}

// What cull16_frustum needs: the camera, its axes (forward, right, up) and the half-angle
// tangents, and the quality limits (max_q bounds df³/dot, the frustum's GSD² over (pitch/f)²).
struct FrustumCullParams {
  float cx, cy, cz, fx, fy, fz, rx, ry, rz, ux, uy, uz, tan_right, tan_up, range2, cos2_inc, max_q;
  int no_incidence_limit, no_gsd_limit;
};

// cull16 for a frustum camera: criterion 1 is "in front of the lens and inside both half
// angles"; q[k] = df³/dot is the lane's squared GSD in units of (pitch/f)² (FrustumCamera::gsd_cm).
__attribute__((target_clones("avx512f", "avx2", "default"))) std::uint32_t cull16_frustum(
    const FrustumCullParams& c, const float* __restrict gx, const float* __restrict gy, const float* __restrict gz,
    const float* __restrict nx, const float* __restrict ny, const float* __restrict nz, const std::int32_t* __restrict gv,
    std::int32_t* __restrict valid, float* __restrict d2, float* __restrict q, scene::RayPacket16* __restrict packet) {
  int in_view = 0, any = 0;
  for (int k = 0; k < 16; ++k) {
    const float dx = c.cx - gx[k], dy = c.cy - gy[k], dz = c.cz - gz[k];  // sample -> camera
    const float dd = dx * dx + dy * dy + dz * dz;
    const float df = -(c.fx * dx + c.fy * dy + c.fz * dz);
    const float dr = -(c.rx * dx + c.ry * dy + c.rz * dz);
    const float du = -(c.ux * dx + c.uy * dy + c.uz * dz);
    const float dot = nx[k] * dx + ny[k] * dy + nz[k] * dz;
    const float df3 = df * df * df;
    const int view = (gv[k] != 0) & (df > 0.0f) & (std::fabs(dr) <= df * c.tan_right) & (std::fabs(du) <= df * c.tan_up);
    const int ok = view & (dot > 0.0f) & (dd <= c.range2) & (c.no_incidence_limit | (dot * dot >= c.cos2_inc * dd)) &
                   (c.no_gsd_limit | (df3 <= c.max_q * dot));
    in_view += view;
    any += ok;
    valid[k] = -ok;
    d2[k] = dd;
    q[k] = dot > 0.0f ? df3 / dot : kInf;
    put_ray(packet, k, c.cx, c.cy, c.cz, gx[k], gy[k], gz[k], nx[k], ny[k], nz[k]);
  }
  return static_cast<std::uint32_t>(in_view) | (static_cast<std::uint32_t>(any) << 16);
}

// The frustum's per-lane best GSD key of one traced packet (smaller q = finer GSD).
__attribute__((target_clones("avx512f", "avx2", "default"))) void keep_best16(const std::int32_t* __restrict valid,
                                                                              const float* __restrict tfar,
                                                                              const float* __restrict q, float* __restrict best) {
  for (int k = 0; k < 16; ++k) {
    const int hit = (valid[k] != 0) & (tfar[k] != -kInf);
    best[k] = (hit & (q[k] < best[k])) ? q[k] : best[k];
  }
}

// Per-sample bookkeeping of one traced packet (AccumulateSink::seen16): counts, best squared
// range, first camera, and the seen area, summed over the lanes pairwise in a fixed order (lanes
// k and k + w for w = 8, 4, 2, 1), so that results do not depend on threads. Multiversioned like
// cull16; returns the number of lanes seen and their area. The sum is taken here, in registers: summed by the
// caller through a stack array, its mixed scalar stores and wider loads stalled store
// forwarding (the hottest lines of the block loop). The best range and the first camera are
// chosen bitwise and stored whole: written as selects, GCC turns them into masked stores behind
// a branch on whether any lane changes, a data-dependent branch (perf, bench city: this
// function's own time fell by a third without it).
struct Seen16 {
  int lanes;   // lanes seen
  float area;  // their area, summed pairwise
};
__attribute__((target_clones("avx512f", "avx2", "default"))) Seen16 accumulate16(
    std::uint32_t cam, const std::int32_t* __restrict valid, const float* __restrict tfar, const float* __restrict d2,
    const float* __restrict area, std::uint32_t* __restrict count, float* __restrict best2, std::uint32_t* __restrict first) {
  int n = 0;
  alignas(64) float seen_area[16];
  for (int k = 0; k < 16; ++k) {
    const float b = best2[k], d = d2[k], a = area[k];
    const std::uint32_t f = first[k];
    const int hit = (valid[k] != 0) & (tfar[k] != -kInf);
    count[k] += static_cast<std::uint32_t>(hit);
    const std::uint32_t closer = 0u - static_cast<std::uint32_t>(hit & (d < b));
    const std::uint32_t bb = std::bit_cast<std::uint32_t>(b);
    best2[k] = std::bit_cast<float>(bb ^ ((bb ^ std::bit_cast<std::uint32_t>(d)) & closer));
    first[k] = f ^ ((f ^ cam) & (0u - static_cast<std::uint32_t>(hit & (f == kNoCamera))));
    seen_area[k] = std::bit_cast<float>(std::bit_cast<std::uint32_t>(a) & (0u - static_cast<std::uint32_t>(hit)));
    n += hit;
  }
  float s8[8], s4[4];
  for (int k = 0; k < 8; ++k) s8[k] = seen_area[k] + seen_area[k + 8];
  for (int k = 0; k < 4; ++k) s4[k] = s8[k] + s8[k + 4];
  // Returned in a register (the two fit one), not through the caller's stack.
  return {n, (s4[0] + s4[2]) + (s4[1] + s4[3])};
}

// The block's finish of one 16-slot group of a cone kernel whose slots are all samples (no
// padding): every slot's results go to the result arrays — for slots no camera saw, the
// defaults those arrays already hold — and its scratch is reset, branch-free, so that it
// vectorises (scatters under AVX-512); slot by slot with a branch on the count it was the
// block loop's largest own cost (a third of it, perf on bench city). `local` gets each slot's
// first camera (its place in the block's list) before the reset, for the caller's tallies of
// the slots seen once, whose mask is returned. Multiversioned like cull16.
__attribute__((target_clones("avx512f", "avx2", "default"))) std::uint32_t finish16(
    const std::uint32_t* __restrict ids, std::uint32_t* __restrict cnt, std::uint32_t* __restrict fst, float* __restrict br2,
    const std::uint32_t* __restrict cam_ids, double gsd_cm_per_m, std::uint32_t* __restrict out_count,
    float* __restrict out_range, float* __restrict out_gsd, std::uint32_t* __restrict out_first, bool rows4,
    std::uint32_t* __restrict local) {
  // Two passes: the arithmetic and the reset over the 16 contiguous slots (vectorised, the
  // selects bitwise), then the stores to the samples' places (scattered; bitwise too, so that
  // no branch depends on whether a slot was seen).
  alignas(64) std::uint32_t n16[16], range16[16], gsd16[16], first16[16];
  std::uint32_t once = 0;
  const std::uint32_t inf_bits = std::bit_cast<std::uint32_t>(kInf);
  for (int k = 0; k < 16; ++k) {
    const std::uint32_t n = cnt[k];
    const std::uint32_t seen = 0u - static_cast<std::uint32_t>(n != 0);
    const float range = std::sqrt(br2[k]);  // +inf where unseen: the default
    const std::uint32_t gsd = std::bit_cast<std::uint32_t>(static_cast<float>(range * gsd_cm_per_m));
    n16[k] = n;
    range16[k] = std::bit_cast<std::uint32_t>(range);
    gsd16[k] = (gsd & seen) | (inf_bits & ~seen);
    local[k] = fst[k] & seen;  // 0 where unseen: a valid place, its camera masked off
    first16[k] = (cam_ids[local[k]] & seen) | (kNoCamera & ~seen);
    once |= static_cast<std::uint32_t>(n == 1) << k;
    cnt[k] = 0, fst[k] = kNoCamera, br2[k] = kInf;
  }
  const auto store = [&](int k, std::uint32_t s) {
    out_count[s] = n16[k];
    out_range[s] = std::bit_cast<float>(range16[k]);
    out_gsd[s] = std::bit_cast<float>(gsd16[k]);
    out_first[s] = first16[k];
  };
  if (rows4) {
    // A whole 4 × 4 bucket of a raster: four runs of four consecutive samples.
    for (int r = 0; r < 16; r += 4)
      for (int c = 0; c < 4; ++c) store(r + c, ids[r] + static_cast<std::uint32_t>(c));
  } else {
    for (int k = 0; k < 16; ++k) store(k, ids[k]);
  }
  return once;
}
}  // namespace

void VisibilityOptions::validate() const {
  cone.validate();
  optics.validate();
  if (frustum) frustum->validate();
  if (!(max_incidence_deg > 0.0 && max_incidence_deg <= 90.0)) throw_usage_error("`max_incidence` must be in (0, 90] degrees");
  if (!(max_range_m > 0.0)) throw_usage_error("`max_range_m` must be positive");
  if (!(max_gsd_cm > 0.0)) throw_usage_error("`max_gsd_cm` must be positive");
}

struct VisibilityKernel::Impl {
  const scene::Scene& scene;
  const Target& target;
  VisibilityOptions opt;
  // The exact height-field walk when the scene is one DEM and the caller asks for it: the same
  // surface as Embree's grid, traced by a DDA over a max pyramid instead of a BVH.
  const scene::HeightFieldOccluder* hf = nullptr;
  // Buildings on one DEM with the walk asked for: the walk for the DEM, Embree for the meshes.
  const scene::HeightFieldOccluder* terrain = nullptr;
  // Whether the rays the quick test leaves open are walked (a large DEM, where Embree's BVH
  // falls out of the caches and the walk is faster) or handed to Embree (a small one, where
  // Embree's coherent packets are: measured below in README, "Height fields").
  bool walk_open_lanes = false;

  // Bucket grid in the scene's float frame.
  float bx0 = 0, by0 = 0, bsize = 1;
  int nbx = 0, nby = 0;
  int nblx = 0, nbly = 0;
  // Each bucket owns whole groups of 16 sample slots (a raster bucket exactly one); a group is
  // one ray packet, so the hot loop has a fixed trip count of 16 that the compiler vectorises.
  std::vector<std::uint32_t> bucket_group;  // nbx·nby + 1: groups of bucket b are [bucket_group[b], bucket_group[b+1])
  std::vector<float> bucket_zmin;
  std::vector<float> bucket_zmax;  // the frustum's bucket test needs the bucket's height span
  // Lowest sample of each block (kBlockBuckets² buckets): the cone's reach over a block, so that
  // a camera visits only the blocks and bucket rows its cone can reach on this terrain, not the
  // square its reach over the target's lowest point would give (on Rainier, 20× more buckets).
  std::vector<float> block_zmin;
  // Per block: whether the seen and unique areas of a camera over it can be summed as doubles,
  // exactly (sums_exactly_in_double), rather than term by term into an ExactSum.
  std::vector<char> block_area_in_double;
  // Slots (16 per group), float frame; slot_valid = -1 for a real sample, 0 for padding, +1 for
  // a real sample whose lifted ray origin is more than HeightFieldOccluder::kAboveM above the
  // walked DEM (cull16_terrain's quick test may then clear its ray of the terrain).
  AlignedVector<float> px, py, pz, qx, qy, qz;  // q = normal
  AlignedVector<float> area;
  AlignedVector<std::int32_t> slot_valid;
  std::vector<float> bucket_box;  // walked DEMs: per bucket its samples' x, y extent (xlo, ylo, xhi, yhi), float frame
  std::vector<std::uint32_t> id;  // target sample index of each slot (kNoSample for padding)
  // Per group: 0 with padding, 1 when its 16 slots are all samples, 2 when moreover its slots
  // are four runs of four consecutive samples (a raster's whole bucket): finish16.
  std::vector<std::uint8_t> group_full;
  static constexpr std::uint32_t kNoSample = 0xFFFFFFFFu;
  // accumulate()'s per-slot working arrays, kept between calls: they are put back with every
  // slot at its default again (each block resets the slots it wrote as it finishes), so a call
  // neither allocates nor fills them (on bench --dem that fill was about 5 MB per call). A
  // second concurrent call, or one after a call that failed part way, gets fresh ones.
  struct Scratch {
    AlignedVector<std::uint32_t> count, first;  // first: the camera's place in its block's list
    AlignedVector<float> best_range2, best_q;
    std::vector<std::uint8_t> group_seen;  // per group: a sample of it seen (the block's finish)
  };
  mutable std::mutex scratch_mutex;
  mutable std::unique_ptr<Scratch> scratch_cache;
  std::unique_ptr<Scratch> take_scratch() const {
    {
      std::lock_guard<std::mutex> lock(scratch_mutex);
      if (scratch_cache) return std::move(scratch_cache);
    }
    auto sc = std::make_unique<Scratch>();
    const std::size_t n = id.size();
    sc->count.assign(n, 0), sc->first.assign(n, kNoCamera), sc->best_range2.assign(n, kInf);
    sc->best_q.assign(opt.frustum ? n : 0, kInf);
    sc->group_seen.assign(n / 16, 0);
    return sc;
  }
  void give_back(std::unique_ptr<Scratch> sc) const {
    std::lock_guard<std::mutex> lock(scratch_mutex);
    if (!scratch_cache) scratch_cache = std::move(sc);
  }
  float zmin = 0, zmax = 0;
  Vec3 origin;
  // Culling constants.
  float tan_half = 1, tan2 = 1, cos2_inc = 0, max_range2 = kInf, max_reach = kInf;
  bool limit_incidence = false;
  double gsd_cm_per_m = 0;
  // Frustum constants: GSD (cm) = frustum_gsd_k_cm · sqrt(q); reach from --max-range and
  // --max-gsd (a lower bound of GSD over the frustum is (pitch/f)·R·cos^1.5 of the corner angle).
  float frustum_reach = kInf, frustum_max_q = kInf;
  double frustum_gsd_k_cm = 0;

  Impl(const scene::Scene& s, const Target& t, const VisibilityOptions& o) : scene(s), target(t), opt(o) {
    opt.validate();
    origin = scene.origin();
    if (opt.height_field_walk) hf = scene.height_field_occluder(), terrain = scene.terrain_occluder();
    if (const scene::HeightFieldOccluder* dem = hf ? hf : terrain) walk_open_lanes = dem->cells() >= opt.walk_from_cells;
    tan_half = static_cast<float>(opt.cone.tan_half());
    tan2 = tan_half * tan_half;
    limit_incidence = opt.max_incidence_deg < 90.0;
    const double ci = std::cos(opt.max_incidence_deg * M_PI / 180.0);
    cos2_inc = static_cast<float>(ci * ci);
    double range = opt.max_range_m;
    if (std::isfinite(opt.max_gsd_cm)) range = std::min(range, opt.optics.range_for_gsd_m(opt.max_gsd_cm));
    if (std::isfinite(range)) {
      max_range2 = static_cast<float>(range * range);
      max_reach = static_cast<float>(range);
    }
    gsd_cm_per_m = opt.optics.gsd_cm(1.0);
    if (opt.frustum) {
      const camera::FrustumCamera& fr = *opt.frustum;
      const double k = fr.pixel_pitch_um() * 1e-6 / (fr.focal_mm * 1e-3);
      frustum_gsd_k_cm = k * 100.0;
      double reach = opt.max_range_m;
      if (std::isfinite(opt.max_gsd_cm)) {
        const double g = opt.max_gsd_cm / 100.0 / k;  // GSD in units of pitch/f
        frustum_max_q = static_cast<float>(g * g);
        const double cos_corner = 1.0 / std::sqrt(1.0 + fr.tan_corner() * fr.tan_corner());
        reach = std::min(reach, g / std::pow(cos_corner, 1.5));
      }
      if (std::isfinite(reach)) frustum_reach = static_cast<float>(reach);
    }
    build_index();
  }

  // On a walked DEM (pure, or under buildings): which slots' ray origins (the sample lifted as
  // put_ray lifts it, the same float arithmetic) are above the DEM; a camera-independent fact
  // of the target, found once here rather than for every ray.
  void mark_starts_above() {
    const scene::HeightFieldOccluder* dem = walked_dem();
    if (!dem) return;
    opt.budget.check("indexing the samples");
    const std::size_t nb = bucket_group.size() - 1;
    bucket_box.assign(4 * nb, 0.0f);
    for (std::size_t b = 0; b < nb; ++b) {
      float xl = kInf, yl = kInf, xh = -kInf, yh = -kInf;
      for (std::size_t k = std::size_t{bucket_group[b]} * 16; k < std::size_t{bucket_group[b + 1]} * 16; ++k) {
        if (slot_valid[k] == 0) continue;
        xl = std::min(xl, px[k]), yl = std::min(yl, py[k]), xh = std::max(xh, px[k]), yh = std::max(yh, py[k]);
      }
      bucket_box[4 * b] = xl, bucket_box[4 * b + 1] = yl, bucket_box[4 * b + 2] = xh, bucket_box[4 * b + 3] = yh;
    }
    for (std::size_t k = 0; k < slot_valid.size(); ++k) {
      if ((k & 0xFFFFF) == 0) opt.budget.check("indexing the samples");  // a clock read per 1 M slots
      if (slot_valid[k] == 0) continue;
      const float ox = px[k] + kSurfaceOffsetM * qx[k], oy = py[k] + kSurfaceOffsetM * qy[k];
      const float oz = pz[k] + kSurfaceOffsetM * qz[k];
      const double z = dem->height_at(ox, oy);
      if (!std::isnan(z) && static_cast<double>(oz) - z > scene::HeightFieldOccluder::kAboveM) slot_valid[k] = 1;
    }
  }

  void build_index() {
    const std::size_t n = target.size();
    double x0, y0, bs;
    if (target.is_raster()) {
      x0 = target.x0;
      y0 = target.band_y0();
      bs = kBucketCells * target.resolution_m;
      nbx = (target.nx + kBucketCells - 1) / kBucketCells;
      nby = (target.ny + kBucketCells - 1) / kBucketCells;
    } else {
      double xl = INFINITY, yl = INFINITY, xh = -INFINITY, yh = -INFINITY;
      for (std::size_t s = 0; s < n; ++s) {
        xl = std::min(xl, target.x[s]);
        xh = std::max(xh, target.x[s]);
        yl = std::min(yl, target.y[s]);
        yh = std::max(yh, target.y[s]);
      }
      if (n == 0) xl = yl = xh = yh = 0;
      const double ext = std::max({xh - xl, yh - yl, 1e-3});
      // About 16 samples per bucket for evenly spread samples.
      const double cells = std::max(1.0, std::sqrt(static_cast<double>(n) / 16.0));
      bs = ext / cells * 1.0001;
      x0 = xl;
      y0 = yl;
      nbx = std::max(1, static_cast<int>(std::ceil((xh - xl) / bs + 1e-9)));
      nby = std::max(1, static_cast<int>(std::ceil((yh - yl) / bs + 1e-9)));
    }
    bx0 = static_cast<float>(x0 - origin.x());
    by0 = static_cast<float>(y0 - origin.y());
    bsize = static_cast<float>(bs);
    nblx = (nbx + kBlockBuckets - 1) / kBlockBuckets;
    nbly = (nby + kBlockBuckets - 1) / kBlockBuckets;

    // Counting sort of samples into buckets; within a bucket samples keep raster order.
    // --max-seconds: a clock read before each pass over the samples (seconds on 36M samples).
    opt.budget.check("indexing the samples");
    const std::size_t nb = static_cast<std::size_t>(nbx) * nby;
    std::vector<std::uint32_t> bucket_of(n), bucket_count(nb, 0);
    for (std::size_t s = 0; s < n; ++s) {
      int i, j;
      if (target.is_raster() && target.cell[s] >= 0) {
        i = (target.cell[s] % target.nx) / kBucketCells;
        j = (target.cell[s] / target.nx) / kBucketCells;
      } else {
        i = std::clamp(static_cast<int>((target.x[s] - x0) / bs), 0, nbx - 1);
        j = std::clamp(static_cast<int>((target.y[s] - y0) / bs), 0, nby - 1);
      }
      bucket_of[s] = static_cast<std::uint32_t>(j) * nbx + i;
      ++bucket_count[bucket_of[s]];
    }
    bucket_group.assign(nb + 1, 0);
    for (std::size_t b = 0; b < nb; ++b) bucket_group[b + 1] = bucket_group[b] + (bucket_count[b] + 15) / 16;
    const std::size_t slots = static_cast<std::size_t>(bucket_group[nb]) * 16;
    px.assign(slots, 0), py.assign(slots, 0), pz.assign(slots, 0), qx.assign(slots, 0), qy.assign(slots, 0);
    qz.assign(slots, 1), area.assign(slots, 0), slot_valid.assign(slots, 0), id.assign(slots, kNoSample);
    std::vector<std::uint32_t> fill(nb);
    for (std::size_t b = 0; b < nb; ++b) fill[b] = bucket_group[b] * 16;
    opt.budget.check("indexing the samples");
    bucket_zmin.assign(nb, kInf);
    bucket_zmax.assign(nb, -kInf);
    zmin = kInf;
    zmax = -kInf;
    for (std::size_t s = 0; s < n; ++s) {
      const std::uint32_t b = bucket_of[s];
      const std::uint32_t k = fill[b]++;
      id[k] = static_cast<std::uint32_t>(s);
      slot_valid[k] = -1;
      px[k] = static_cast<float>(target.x[s] - origin.x());
      py[k] = static_cast<float>(target.y[s] - origin.y());
      pz[k] = static_cast<float>(target.z[s] - origin.z());
      qx[k] = target.nx_[s];
      qy[k] = target.ny_[s];
      qz[k] = target.nz_[s];
      area[k] = target.area_m2[s];
      bucket_zmin[b] = std::min(bucket_zmin[b], pz[k]);
      bucket_zmax[b] = std::max(bucket_zmax[b], pz[k]);
      zmin = std::min(zmin, pz[k]);
      zmax = std::max(zmax, pz[k]);
    }
    mark_starts_above();
    group_full.assign(slots / 16, 2);
    for (std::size_t k = 0; k < slots; ++k) {
      std::uint8_t& f = group_full[k / 16];
      if (id[k] == kNoSample) f = 0;
      else if (f == 2 && k % 4 != 0 && id[k] != id[k - 1] + 1) f = 1;
    }
    block_zmin.assign(static_cast<std::size_t>(nblx) * nbly, kInf);
    for (int j = 0; j < nby; ++j)
      for (int i = 0; i < nbx; ++i) {
        float& m = block_zmin[static_cast<std::size_t>(j / kBlockBuckets) * nblx + i / kBlockBuckets];
        m = std::min(m, bucket_zmin[static_cast<std::size_t>(j) * nbx + i]);
      }
    mark_area_in_double();
  }

  // A camera's seen area over a block is a sum of per-packet float sums of the slots' areas,
  // its unique area a sum of slot areas; ExactSum rounds each term to 2⁻⁴⁰ and adds it exactly.
  // When every nonzero area of the block is a normal float of at least 2⁻¹⁷, every such term (a
  // float sum of them) is a multiple of q = the unit in the last place of the smallest area,
  // itself a multiple of 2⁻⁴⁰: ExactSum takes it unrounded, and a double adds up to 2⁵² q of
  // such terms with no rounding at all. A block whose areas total under 2⁵¹ q (each slot counts
  // once per camera; float sums exceed the exact sums by < 1e-6) is summed in doubles and each
  // camera's total added to its ExactSum once: the same bits, at one addition per packet.
  void mark_area_in_double() {
    const std::size_t nblocks = static_cast<std::size_t>(nblx) * nbly;
    std::vector<float> min_area(nblocks, kInf);
    std::vector<double> total(nblocks, 0.0);
    std::vector<char> bad(nblocks, 0);
    for (int j = 0; j < nby; ++j)
      for (int i = 0; i < nbx; ++i) {
        const std::size_t b = static_cast<std::size_t>(j) * nbx + i;
        const std::size_t blk = static_cast<std::size_t>(j / kBlockBuckets) * nblx + i / kBlockBuckets;
        for (std::size_t k = std::size_t{bucket_group[b]} * 16; k < std::size_t{bucket_group[b + 1]} * 16; ++k) {
          const float a = area[k];
          if (a == 0.0f) continue;
          if (!(a >= 0x1p-17f && a <= 0x1p100f)) bad[blk] = 1;
          min_area[blk] = std::min(min_area[blk], a);
          total[blk] += static_cast<double>(a);
        }
      }
    block_area_in_double.assign(nblocks, 0);
    for (std::size_t blk = 0; blk < nblocks; ++blk) {
      if (bad[blk]) continue;
      const double q = min_area[blk] == kInf ? 1.0 : std::ldexp(1.0, std::ilogb(min_area[blk]) - 23);
      block_area_in_double[blk] = total[blk] <= std::ldexp(q, 51) ? 1 : 0;
    }
  }

  // The cone's reach over ground at float-frame height z: (cz − z)·tan(α/2) capped by the
  // range; negative when the camera is not above z.
  float cone_reach(float cz, float z) const {
    const float h = cz - z;
    return h > 0 ? std::min(h * tan_half, max_reach) : -1.0f;
  }

  // Can the cone of a camera at (cx, cy, cz) reach block `block` at all (its lowest sample)?
  bool cone_reaches_block(float cx, float cy, float cz, std::size_t block) const {
    const float reach = cone_reach(cz, block_zmin[block]);
    if (!(reach >= 0)) return false;
    const int bi = static_cast<int>(block % nblx), bj = static_cast<int>(block / nblx);
    const float xlo = bx0 + static_cast<float>(bi * kBlockBuckets) * bsize, xhi = xlo + kBlockBuckets * bsize;
    const float ylo = by0 + static_cast<float>(bj * kBlockBuckets) * bsize, yhi = ylo + kBlockBuckets * bsize;
    const float dx = cx < xlo ? xlo - cx : (cx > xhi ? cx - xhi : 0.0f);
    const float dy = cy < ylo ? ylo - cy : (cy > yhi ? cy - yhi : 0.0f);
    // One bucket of slack: the bucket tests below decide, this only must not drop a block early.
    const float r = reach + bsize;
    return dx * dx + dy * dy <= r * r;
  }

  // The buckets of row jb within [i0, i1] the cone can reach: the disc of the reach over the
  // lowest sample of the row's blocks there, one bucket of slack each side (the bucket test
  // still decides each bucket, so this changes no result, only what is looked at).
  bool cone_row(float cx, float cz, int jb, float ddy, int& i0, int& i1) const {
    float zlo = kInf;
    const std::size_t row = static_cast<std::size_t>(jb / kBlockBuckets) * nblx;
    for (int bi = i0 / kBlockBuckets; bi <= i1 / kBlockBuckets; ++bi) zlo = std::min(zlo, block_zmin[row + bi]);
    const float reach = cone_reach(cz, zlo);
    if (!(reach >= 0) || ddy > reach) return false;
    const float half = std::sqrt(std::max(0.0f, reach * reach - ddy * ddy));
    // Clamped as floats first: a very wide cone's span must not overflow the int conversion.
    const float lo = std::floor((cx - half - bx0) / bsize) - 1.0f, hi = std::floor((cx + half - bx0) / bsize) + 1.0f;
    i0 = std::max(i0, static_cast<int>(std::clamp(lo, static_cast<float>(i0), static_cast<float>(i1) + 1.0f)));
    i1 = std::min(i1, static_cast<int>(std::clamp(hi, static_cast<float>(i0) - 1.0f, static_cast<float>(i1))));
    return i0 <= i1;
  }

  struct BucketRange {
    int i0, i1, j0, j1;  // inclusive; empty when i0 > i1
    bool empty() const { return i0 > i1 || j0 > j1; }
  };

  // Buckets that can hold samples inside the camera's footprint bound.
  BucketRange footprint(float cx, float cy, float cz) const {
    const float h = cz - zmin;
    if (!(h > 0) || id.empty()) return {0, -1, 0, -1};
    const float r = std::min(h * tan_half, max_reach);
    const int i0 = std::max(0, static_cast<int>(std::floor((cx - r - bx0) / bsize)));
    const int i1 = std::min(nbx - 1, static_cast<int>(std::floor((cx + r - bx0) / bsize)));
    const int j0 = std::max(0, static_cast<int>(std::floor((cy - r - by0) / bsize)));
    const int j1 = std::min(nby - 1, static_cast<int>(std::floor((cy + r - by0) / bsize)));
    return {i0, i1, j0, j1};
  }

  // One camera as the hot loop sees it: float-frame position, for a frustum its axes and the
  // inward normals of its four side planes, and the buckets its footprint bound covers.
  struct Shot {
    float cx = 0, cy = 0, cz = 0;
    float f[3] = {0, 0, -1}, r[3] = {1, 0, 0}, u[3] = {0, 1, 0};
    float side[4][3] = {};
    BucketRange br{0, -1, 0, -1};
  };

  // Buckets overlapping the XY box [xl, xh] × [yl, yh] (float frame); infinite sides allowed.
  BucketRange buckets_of_box(double xl, double yl, double xh, double yh) const {
    if (!(xl <= xh && yl <= yh) || id.empty()) return {0, -1, 0, -1};
    const double gx1 = bx0 + static_cast<double>(nbx) * bsize, gy1 = by0 + static_cast<double>(nby) * bsize;
    if (xh < bx0 || yh < by0 || xl > gx1 || yl > gy1) return {0, -1, 0, -1};
    xl = std::max(xl, static_cast<double>(bx0)), yl = std::max(yl, static_cast<double>(by0));
    xh = std::min(xh, gx1), yh = std::min(yh, gy1);
    return {std::max(0, static_cast<int>(std::floor((xl - bx0) / bsize))),
            std::min(nbx - 1, static_cast<int>(std::floor((xh - bx0) / bsize))),
            std::max(0, static_cast<int>(std::floor((yl - by0) / bsize))),
            std::min(nby - 1, static_cast<int>(std::floor((yh - by0) / bsize)))};
  }

  Shot make_shot(const camera::Pose& pose) const {
    Shot s;
    const Vec3 p = to_float_frame(pose.position);
    s.cx = static_cast<float>(p.x()), s.cy = static_cast<float>(p.y()), s.cz = static_cast<float>(p.z());
    if (!opt.frustum) {
      s.br = footprint(s.cx, s.cy, s.cz);
      return s;
    }
    const camera::FrustumCamera& fr = *opt.frustum;
    camera::CameraAxes a = camera::axes_of(pose);
    a.position = p;
    for (int k = 0; k < 3; ++k) {
      s.f[k] = static_cast<float>(a.forward[k]);
      s.r[k] = static_cast<float>(a.right[k]);
      s.u[k] = static_cast<float>(a.up[k]);
    }
    const double tr = fr.tan_half_right(), tu = fr.tan_half_up();
    const Vec3 side[4] = {tr * a.forward - a.right, tr * a.forward + a.right, tu * a.forward - a.up, tu * a.forward + a.up};
    for (int q = 0; q < 4; ++q)
      for (int k = 0; k < 3; ++k) s.side[q][k] = static_cast<float>(side[q][k]);
    if (id.empty()) return s;
    const auto box = fr.xy_bound(a, zmin, zmax);
    double xl = -INFINITY, yl = -INFINITY, xh = INFINITY, yh = INFINITY;
    if (box) xl = (*box)[0], yl = (*box)[1], xh = (*box)[2], yh = (*box)[3];
    if (std::isfinite(frustum_reach)) {
      xl = std::max(xl, p.x() - frustum_reach), xh = std::min(xh, p.x() + frustum_reach);
      yl = std::max(yl, p.y() - frustum_reach), yh = std::min(yh, p.y() + frustum_reach);
    }
    s.br = buckets_of_box(xl, yl, xh, yh);
    return s;
  }

  // The frustum's bucket test: the bucket's box (XY cell × its samples' height span) lies wholly
  // outside one side plane, or beyond the reach. 1 cm of slack keeps float rounding conservative.
  bool bucket_outside_frustum(const Shot& s, std::size_t b, float xlo, float xhi, float ylo, float yhi) const {
    const float zlo = bucket_zmin[b], zhi = bucket_zmax[b];
    for (const auto& n : s.side) {
      const float m = n[0] * ((n[0] > 0 ? xhi : xlo) - s.cx) + n[1] * ((n[1] > 0 ? yhi : ylo) - s.cy) +
                      n[2] * ((n[2] > 0 ? zhi : zlo) - s.cz);
      if (m < -0.01f) return true;
    }
    if (frustum_reach == kInf) return false;
    const float ddx = s.cx < xlo ? xlo - s.cx : (s.cx > xhi ? s.cx - xhi : 0.0f);
    const float ddy = s.cy < ylo ? ylo - s.cy : (s.cy > yhi ? s.cy - yhi : 0.0f);
    const float ddz = s.cz < zlo ? zlo - s.cz : (s.cz > zhi ? s.cz - zhi : 0.0f);
    return ddx * ddx + ddy * ddy + ddz * ddz > frustum_reach * frustum_reach;
  }

  // A lower bound of the squared distance from the camera to every sample of bucket b: the box
  // (XY cell × its samples' height span) grown by 1 cm, which covers float rounding of the
  // cell edges and of the samples' own ranges (≈ 1e-7 relative), less 1e-5 relative.
  float min_range2(const Shot& s, std::size_t b, float xlo, float xhi, float ylo, float yhi) const {
    constexpr float kSlackM = 0.01f;
    auto gap = [](float c, float lo, float hi) { return c < lo ? lo - c : (c > hi ? c - hi : 0.0f); };
    const float dx = std::max(0.0f, gap(s.cx, xlo, xhi) - kSlackM);
    const float dy = std::max(0.0f, gap(s.cy, ylo, yhi) - kSlackM);
    const float dz = std::max(0.0f, gap(s.cz, bucket_zmin[b], bucket_zmax[b]) - kSlackM);
    return (dx * dx + dy * dy + dz * dz) * (1.0f - 1e-5f);
  }

  // The hot loop. Sink provides on_packet(mask, packet), seen(camera, slot, range_m),
  // footprint(n) and optionally skip(slot), prune16(...) and keep_bucket(bucket, min_range2);
  // it is a template parameter so nothing is dispatched per sample.
  template <bool kFrustum, class Sink>
  std::uint64_t trace_camera(std::uint32_t cam, const Shot& shot, const BucketRange& br, Sink& sink) const {
    const float cx = shot.cx, cy = shot.cy, cz = shot.cz;
    scene::RayPacket16 packet;
    scene::PacketMask16 mask, trace;  // the lanes to account for; those still to trace
    alignas(64) float d2[16];
    alignas(64) float q[16];
    for (int k = 0; k < 16; ++k) {
      packet.tnear[k] = 0.0f;
      packet.time[k] = 0.0f;
      packet.mask[k] = 0xFFFFFFFFu;
      packet.id[k] = static_cast<std::uint32_t>(k);
      packet.flags[k] = 0;
      packet.tfar[k] = 1.0f;
    }
    std::uint64_t rays = 0;
    // Local restrict pointers: the packet is written in the same loop, and without them the
    // compiler must assume those stores may alias the slot arrays and gives up vectorising.
    const float* __restrict spx = px.data();
    const float* __restrict spy = py.data();
    const float* __restrict spz = pz.data();
    const float* __restrict sqx = qx.data();
    const float* __restrict sqy = qy.data();
    const float* __restrict sqz = qz.data();
    const std::int32_t* __restrict svalid = slot_valid.data();
    const CullParams cp{cx, cy, cz, tan2, max_range2, cos2_inc, limit_incidence ? 0 : 1};
    // The DEM the quick terrain test is for (cone cameras on a walked DEM), else nullptr.
    const scene::HeightFieldOccluder* const dem = kFrustum ? nullptr : walked_dem();
    const FrustumCullParams fp{cx,
                               cy,
                               cz,
                               shot.f[0],
                               shot.f[1],
                               shot.f[2],
                               shot.r[0],
                               shot.r[1],
                               shot.r[2],
                               shot.u[0],
                               shot.u[1],
                               shot.u[2],
                               opt.frustum ? static_cast<float>(opt.frustum->tan_half_right()) : 0.0f,
                               opt.frustum ? static_cast<float>(opt.frustum->tan_half_up()) : 0.0f,
                               frustum_reach * frustum_reach,
                               cos2_inc,
                               frustum_max_q,
                               limit_incidence ? 0 : 1,
                               frustum_max_q == kInf ? 1 : 0};
    for (int jb = br.j0; jb <= br.j1; ++jb) {
      const float ylo = by0 + jb * bsize, yhi = ylo + bsize;
      const float ddy = cy < ylo ? ylo - cy : (cy > yhi ? cy - yhi : 0.0f);
      int row_i0 = br.i0, row_i1 = br.i1;
      if constexpr (!kFrustum) {
        if (!cone_row(cx, cz, jb, ddy, row_i0, row_i1)) continue;
      }
      for (int ib = row_i0; ib <= row_i1; ++ib) {
        const std::size_t b = static_cast<std::size_t>(jb) * nbx + ib;
        const std::uint32_t g0 = bucket_group[b], g1 = bucket_group[b + 1];
        if (g0 == g1) continue;
        const float xlo = bx0 + ib * bsize, xhi = xlo + bsize;
        // The next bucket's slots (the next in this row, else the row above's first as far as
        // this row's span tells) are fetched while this one is culled and traced: a camera's
        // buckets are scattered over the target's arrays, and the cull waited for memory.
        if (ib < row_i1 || jb < br.j1) {
          const std::size_t bn = ib < row_i1 ? b + 1 : static_cast<std::size_t>(jb + 1) * nbx + row_i0;
          const std::size_t s1 = static_cast<std::size_t>(bucket_group[bn]) * 16;
          for (const float* a : {spx, spy, spz, sqx, sqy, sqz}) __builtin_prefetch(a + s1);  // one line each (aligned)
          __builtin_prefetch(svalid + s1);
        }
        if constexpr (kFrustum) {
          if (bucket_outside_frustum(shot, b, xlo, xhi, ylo, yhi)) continue;
        } else {
          const float reach = cone_reach(cz, bucket_zmin[b]);
          if (!(reach >= 0)) continue;
          const float ddx = cx < xlo ? xlo - cx : (cx > xhi ? cx - xhi : 0.0f);
          if (ddx * ddx + ddy * ddy > reach * reach) continue;
        }
        if constexpr (requires { sink.keep_bucket(std::uint32_t{0}, 0.0f); }) {
          if (!sink.keep_bucket(static_cast<std::uint32_t>(b), min_range2(shot, b, xlo, xhi, ylo, yhi))) continue;
        }
        // The terrain's slope bound around this bucket's rays (their origins lie in the bucket's
        // sample box, lifted 1 cm at most; they end at the camera), for cull16_terrain's quick test.
        float slope = kInf;
        if constexpr (!kFrustum) {
          if (dem) {
            constexpr float kLift = 2 * kSurfaceOffsetM;
            slope =
                dem->slope_bound_box(std::min(bucket_box[4 * b], cx) - kLift, std::min(bucket_box[4 * b + 1], cy) - kLift,
                                     std::max(bucket_box[4 * b + 2], cx) + kLift, std::max(bucket_box[4 * b + 3], cy) + kLift);
          }
        }
        for (std::uint32_t g = g0; g < g1; ++g) {
          const std::size_t s0 = static_cast<std::size_t>(g) * 16;
          const float* __restrict gx = spx + s0;
          const float* __restrict gy = spy + s0;
          const float* __restrict gz = spz + s0;
          const float* __restrict nx = sqx + s0;
          const float* __restrict ny = sqy + s0;
          const float* __restrict nz = sqz + s0;
          const std::int32_t* __restrict gv = svalid + s0;
          int in_cone, any;
          bool walk = true;
          auto cull = [&](const std::int32_t* lanes) {
            if constexpr (kFrustum) return cull16_frustum(fp, gx, gy, gz, nx, ny, nz, lanes, mask.valid, d2, q, &packet);
            else {
              if (!dem) return cull16(cp, gx, gy, gz, nx, ny, nz, lanes, mask.valid, d2, &packet);
              const std::uint32_t r =
                  cull16_terrain(cp, gx, gy, gz, nx, ny, nz, lanes, mask.valid, d2, &packet, slope, trace.valid);
              walk = (r >> 31) != 0;
              return r & 0x7FFFFFFFu;
            }
          };
          if constexpr (requires { sink.skip(std::uint32_t{0}); }) {
            // Sinks may drop samples before tracing (incremental coverage: samples others see).
            alignas(64) std::int32_t gv2[16];
            for (int k = 0; k < 16; ++k) gv2[k] = (gv[k] != 0 && !sink.skip(static_cast<std::uint32_t>(s0 + k))) ? gv[k] : 0;
            const std::uint32_t r = cull(gv2);
            in_cone = static_cast<int>(r & 0xFFFFu), any = static_cast<int>(r >> 16);
          } else {
            const std::uint32_t r = cull(gv);
            in_cone = static_cast<int>(r & 0xFFFFu), any = static_cast<int>(r >> 16);
          }
          sink.footprint(in_cone);
          if constexpr (requires { sink.prune16(s0, mask, d2); }) {
            if (any != 0) any = sink.prune16(s0, mask, d2);
          }
          if (any == 0) continue;
          for (int k = 0; k < 16; ++k) packet.tfar[k] = 1.0f;
          sink.on_packet(mask, packet);
          if constexpr (kFrustum) {
            occlude(mask, mask, true, packet);
          } else if (!dem) {
            occlude(mask, mask, true, packet);
          } else {
            if constexpr (requires { sink.prune16(s0, mask, d2); })
              for (int k = 0; k < 16; ++k) trace.valid[k] &= mask.valid[k];
            occlude(mask, trace, walk, packet);
          }
          rays += static_cast<std::uint64_t>(any);
          if constexpr (requires { sink.seen16(cam, s0, mask, packet, d2, q); }) {
            sink.seen16(cam, s0, mask, packet, d2, kFrustum ? q : nullptr);
          } else {
            for (int k = 0; k < 16; ++k)
              if (mask.valid[k] != 0 && packet.tfar[k] != -kInf)
                sink.seen(cam, static_cast<std::uint32_t>(s0 + k), std::sqrt(d2[k]));
          }
        }
      }
    }
    return rays;
  }

  Vec3 to_float_frame(const Vec3& p) const { return p - origin; }

  // The lanes of `all` that meet the scene get tfar = -inf. `dem` holds the lanes whose DEM part
  // is still open (cull16_terrain's quick test cleared the others of the terrain; `any_dem` when
  // there is one). On a large walked DEM the height-field walk decides those (with buildings, Embree over
  // the meshes decides every lane first, the walk those of `dem` still clear: occluded when
  // either says so); on a small one Embree does; with no walked DEM, Embree over everything
  // (`dem` is then `all`).
  void occlude(const scene::PacketMask16& all, const scene::PacketMask16& dem, bool any_dem, scene::RayPacket16& p) const {
    if (!hf && !terrain) return scene.occluded16(all, p, true);
    if (!walk_open_lanes) {
      // A DEM whose BVH stays in cache: Embree over the whole scene for the lanes still open,
      // the meshes alone for those the quick test cleared of the terrain.
      if (any_dem) scene.occluded16(dem, p, true);
      if (!terrain) return;
      scene::PacketMask16 cleared;
      int any = 0;
      for (int k = 0; k < 16; ++k) {
        cleared.valid[k] = (all.valid[k] != 0 && dem.valid[k] == 0) ? -1 : 0;
        any |= cleared.valid[k];
      }
      if (any != 0) scene.occluded16_meshes(cleared, p, true);
      return;
    }
    if (hf) {
      if (any_dem) hf->occluded16(dem, p);
      return;
    }
    scene.occluded16_meshes(all, p, true);
    if (!any_dem) return;
    scene::PacketMask16 rest;
    int any = 0;
    for (int k = 0; k < 16; ++k) {
      rest.valid[k] = (dem.valid[k] != 0 && p.tfar[k] != -kInf) ? -1 : 0;
      any |= rest.valid[k];
    }
    if (any != 0) terrain->occluded16(rest, p);
  }

  // The DEM the walk answers for (pure, or under buildings), else nullptr.
  const scene::HeightFieldOccluder* walked_dem() const { return hf ? hf : terrain; }

  // The camera model is chosen once per camera, not per sample (STYLE.md: dispatch per batch).
  template <class Sink>
  std::uint64_t trace(std::uint32_t cam, const Shot& shot, const BucketRange& br, Sink& sink) const {
    return opt.frustum ? trace_camera<true>(cam, shot, br, sink) : trace_camera<false>(cam, shot, br, sink);
  }

  // One camera's whole footprint traced into `sink`; a camera under the surface sees nothing.
  template <class Sink>
  std::uint64_t trace_whole_camera(const camera::Pose& camera, Sink& sink) const {
    opt.budget.check("the visibility kernel");  // per camera: the optimizer's probes, visible sets
    if (below_surface(camera.position)) return 0;
    const Shot shot = make_shot(camera);
    if (shot.br.empty()) return 0;
    return trace(0, shot, shot.br, sink);
  }

  bool below_surface(const Vec3& p) const {
    if (hf) {
      // On a pure DEM the grid's own triangle answers at once (a scene query per camera was a
      // tenth of the kernel's time on bench --dem); the scene decides within 1 cm of it,
      // where Embree's rounding could.
      const Vec3 f = to_float_frame(p);
      const double z = hf->height_at(f.x(), f.y());
      if (!std::isnan(z) && std::abs(f.z() - z) > 0.01) return f.z() < z;
    }
    const auto top = scene.top_surface(p.x(), p.y());
    return top && top->position.z() > p.z();
  }

  // Cameras overlapping each block, ascending (the order every block traces them in).
  std::vector<std::vector<std::uint32_t>> cameras_per_block(const std::vector<camera::Pose>& cams, std::vector<Shot>& shots,
                                                            std::vector<char>& below) const {
    std::vector<std::vector<std::uint32_t>> per_block(static_cast<std::size_t>(nblx) * nbly);
    below.assign(cams.size(), 0);
    shots.assign(cams.size(), Shot{});
    for (std::size_t c = 0; c < cams.size(); ++c) {
      if (below_surface(cams[c].position)) {
        below[c] = 1;
        continue;
      }
      shots[c] = make_shot(cams[c]);
      const BucketRange br = shots[c].br;
      if (br.empty()) continue;
      for (int bj = br.j0 / kBlockBuckets; bj <= br.j1 / kBlockBuckets; ++bj)
        for (int bi = br.i0 / kBlockBuckets; bi <= br.i1 / kBlockBuckets; ++bi) {
          const std::size_t blk = static_cast<std::size_t>(bj) * nblx + bi;
          if (!opt.frustum && !cone_reaches_block(shots[c].cx, shots[c].cy, shots[c].cz, blk)) continue;
          per_block[blk].push_back(static_cast<std::uint32_t>(c));
        }
    }
    return per_block;
  }

  BucketRange block_range(std::size_t block) const {
    const int bi = static_cast<int>(block % nblx), bj = static_cast<int>(block / nblx);
    return {bi * kBlockBuckets, std::min(nbx - 1, (bi + 1) * kBlockBuckets - 1), bj * kBlockBuckets,
            std::min(nby - 1, (bj + 1) * kBlockBuckets - 1)};
  }

  static BucketRange intersect(const BucketRange& a, const BucketRange& b) {
    return {std::max(a.i0, b.i0), std::min(a.i1, b.i1), std::max(a.j0, b.j0), std::min(a.j1, b.j1)};
  }

  // Runs `make_sink(block)`'s sink over every (block, camera) pair, in parallel over blocks.
  struct NoAfterBlock {
    template <class Sink>
    void operator()(std::size_t, Sink&) const {}
  };
  // `after_block(block, sink)` runs once a block's cameras are all traced, on the same thread.
  template <class SinkFactory, class AfterBlock = NoAfterBlock>
  void for_each_block(const std::vector<Shot>& shots, const std::vector<std::vector<std::uint32_t>>& per_block,
                      SinkFactory&& make_sink, const std::function<void(double)>* progress = nullptr,
                      AfterBlock&& after_block = AfterBlock{}) const {
    std::uint64_t total = 0;
    for (const auto& b : per_block) total += b.size();
    std::atomic<std::uint64_t> done{0};
    parallel_for(per_block.size(), 1, [&](std::size_t b0, std::size_t b1) {
      for (std::size_t blk = b0; blk < b1; ++blk) {
        if (progress && *progress && !per_block[blk].empty())
          (*progress)(static_cast<double>(done.fetch_add(per_block[blk].size()) + per_block[blk].size()) /
                      static_cast<double>(total));
        if (per_block[blk].empty()) continue;
        auto sink = make_sink(blk);
        const BucketRange block = block_range(blk);
        const std::vector<std::uint32_t>& cams = per_block[blk];
        for (std::size_t i = 0; i < cams.size(); ++i) {
          const std::uint32_t c = cams[i];
          // --max-seconds: one clock read per (block, camera), against hundreds of rays each.
          opt.budget.check("the visibility kernel");
          const BucketRange br = intersect(shots[c].br, block);
          if (br.empty()) continue;
          if constexpr (requires { sink.begin_camera(std::uint32_t{0}); }) sink.begin_camera(static_cast<std::uint32_t>(i));
          sink.rays += trace(c, shots[c], br, sink);
          sink.end_camera(c);
        }
        sink.finish();
        after_block(blk, sink);
      }
    });
  }
};

namespace {

// Per-block accumulation sink: writes only the samples of its own block.
struct AccumulateSink {
  std::uint32_t* count = nullptr;
  float* best_range2 = nullptr;    // squared: no sqrt in the hot loop (it would not vectorise); rooted at the end
  std::uint32_t* first = nullptr;  // the first camera's place in the block's camera list (local_cam)
  const float* area = nullptr;
  struct CameraTally {
    std::uint32_t camera;
    std::uint64_t seen;
    ExactSum area_m2;
  };
  std::vector<CameraTally>* tallies = nullptr;
  std::uint64_t* rays_out = nullptr;
  std::uint64_t* pairs_out = nullptr;
  std::uint8_t* group_seen = nullptr;  // set for each group with a sample seen, for the block's finish
  float* best_q = nullptr;             // frustum only: per-slot best GSD key (cull16_frustum's q)
  bool area_in_double = false;         // Impl::block_area_in_double of this block
  std::uint64_t rays = 0;
  std::uint64_t footprint_pairs = 0;
  std::uint32_t local_cam = 0;  // the camera being traced: its place in the block's list
  std::uint64_t cur_seen = 0;
  double cur_area_double = 0.0;
  ExactSum cur_area;

  void on_packet(const scene::PacketMask16&, const scene::RayPacket16&) {}
  void footprint(int n) { footprint_pairs += static_cast<std::uint64_t>(n); }
  void begin_camera(std::uint32_t local) { local_cam = local; }
  // The whole packet at once, branch-free over its 16 contiguous slots (vectorised); the area
  // is summed per packet in a fixed pairwise order (accumulate16), so results do not depend on
  // threads.
  void seen16(std::uint32_t, std::size_t s0, const scene::PacketMask16& mask, const scene::RayPacket16& packet, const float* d2,
              const float* q) {
    if (q != nullptr) keep_best16(mask.valid, packet.tfar, q, best_q + s0);
    std::uint32_t* __restrict c = count + s0;
    float* __restrict br = best_range2 + s0;
    std::uint32_t* __restrict fc = first + s0;
    const float* __restrict ar = area + s0;
    const Seen16 seen = accumulate16(local_cam, mask.valid, packet.tfar, d2, ar, c, br, fc);
    const int n = seen.lanes;
    const float seen_area = seen.area;
    group_seen[s0 / 16] |= static_cast<std::uint8_t>(n != 0);
    cur_seen += static_cast<std::uint64_t>(n);
    if (area_in_double) cur_area_double += static_cast<double>(seen_area);
    else cur_area += seen_area;
  }
  void end_camera(std::uint32_t cam) {
    if (area_in_double) cur_area += cur_area_double;
    if (cur_seen > 0) tallies->push_back({cam, cur_seen, cur_area});
    cur_seen = 0;
    cur_area_double = 0.0;
    cur_area = ExactSum{};
  }
  void finish() {
    *rays_out = rays;
    *pairs_out = footprint_pairs;
  }
};

struct FilteredListSink {
  const std::uint32_t* id;
  const std::uint32_t* skip_mask;
  std::vector<std::uint32_t>* out;
  void on_packet(const scene::PacketMask16&, const scene::RayPacket16&) {}
  void footprint(int) {}
  bool skip(std::uint32_t slot) const { return skip_mask[id[slot]] != 0; }
  void seen(std::uint32_t, std::uint32_t slot, float) { out->push_back(id[slot]); }
};

// FilteredListSink that passes over buckets with no sample left to trace.
struct BucketFilteredListSink : FilteredListSink {
  const std::uint32_t* open;
  bool keep_bucket(std::uint32_t bucket, float) const { return open[bucket] != 0; }
};

// Asks a caller's filter, after the cone and range tests and before any ray, whether each
// in-cone sample is worth a ray (the GSD optimizer: only samples this camera could see best).
struct PredicateListSink {
  const std::uint32_t* id;
  VisibilityKernel::SampleFilter keep;
  const void* ctx;
  std::vector<std::uint32_t>* out;
  void on_packet(const scene::PacketMask16&, const scene::RayPacket16&) {}
  void footprint(int) {}
  int prune16(std::size_t s0, scene::PacketMask16& mask, const float* d2) const {
    int any = 0;
    for (int k = 0; k < 16; ++k) {
      if (mask.valid[k] == 0) continue;
      if (keep(ctx, id[s0 + k], d2[k])) ++any;
      else mask.valid[k] = 0;
    }
    return any;
  }
  void seen(std::uint32_t, std::uint32_t slot, float) { out->push_back(id[slot]); }
};

// PredicateListSink that also asks the caller once per bucket, so that buckets whose samples
// it would all reject cost no cone test either.
struct BucketPredicateListSink : PredicateListSink {
  VisibilityKernel::BucketFilter bucket_keep;
  bool keep_bucket(std::uint32_t bucket, float min_range2_m2) const { return bucket_keep(ctx, bucket, min_range2_m2); }
};

struct ListSink {
  const std::uint32_t* id;
  std::vector<std::uint32_t>* out;
  void on_packet(const scene::PacketMask16&, const scene::RayPacket16&) {}
  void footprint(int) {}
  void seen(std::uint32_t, std::uint32_t slot, float) { out->push_back(id[slot]); }
};

struct RecordSink {
  std::vector<scene::RayPacket16>* packets;
  std::vector<scene::PacketMask16>* masks;
  std::uint64_t rays = 0;
  void on_packet(const scene::PacketMask16& m, const scene::RayPacket16& p) {
    packets->push_back(p);
    masks->push_back(m);
  }
  void footprint(int) {}
  void seen(std::uint32_t, std::uint32_t, float) {}
  void end_camera(std::uint32_t) {}
  void finish() {}
};

}  // namespace

VisibilityKernel::VisibilityKernel(const scene::Scene& scene, const Target& target, const VisibilityOptions& options)
    : impl_(std::make_unique<Impl>(scene, target, options)) {}
VisibilityKernel::~VisibilityKernel() = default;

const Target& VisibilityKernel::target() const { return impl_->target; }
const VisibilityOptions& VisibilityKernel::options() const { return impl_->opt; }
bool VisibilityKernel::below_surface(const Vec3& camera) const { return impl_->below_surface(camera); }

namespace {
// Every camera at nadir, heading north: what the Vec3 overloads mean.
std::vector<camera::Pose> nadir_poses(const std::vector<Vec3>& cameras) {
  std::vector<camera::Pose> poses(cameras.size());
  for (std::size_t c = 0; c < cameras.size(); ++c) poses[c].position = cameras[c];
  return poses;
}
}  // namespace

CoverageResult VisibilityKernel::accumulate(const std::vector<Vec3>& cameras, const std::function<void(double)>& progress) const {
  return accumulate(nadir_poses(cameras), progress);
}

CoverageResult VisibilityKernel::accumulate(const std::vector<camera::Pose>& cameras,
                                            const std::function<void(double)>& progress) const {
  const Impl& im = *impl_;
  std::unique_ptr<Impl::Scratch> scratch = im.take_scratch();
  AlignedVector<std::uint32_t>& count = scratch->count;
  AlignedVector<std::uint32_t>& first = scratch->first;
  AlignedVector<float>& best_range2 = scratch->best_range2;
  AlignedVector<float>& best_q = scratch->best_q;
  std::vector<char> below;
  std::vector<Impl::Shot> shots;
  const auto per_block = im.cameras_per_block(cameras, shots, below);
  const std::size_t nblocks = per_block.size();
  std::vector<std::vector<AccumulateSink::CameraTally>> tallies(nblocks), uniques(nblocks);
  std::vector<std::uint64_t> block_rays(nblocks, 0), block_pairs(nblocks, 0);
  CoverageResult r;
  const std::size_t ns = im.target.size();
  // Every sample has one slot, and the result arrays (PerSample, not zeroed) get their
  // defaults one of two ways. Where the cameras' footprint bounds hold at least two samples per
  // sample (most samples will be seen: a survey), each block's finish writes its unseen groups
  // too (write_unseen), every sample once; filled first and then written again they cost 16
  // bytes per sample of memory traffic for nothing (2 % of bench city's kernel). Where they hold
  // fewer (sparse cameras over a large DEM: most samples stay unseen), a contiguous fill first
  // is cheaper than writing group by group (bench --dem: 1.3x the kernel's time otherwise).
  std::uint64_t bound_groups = 0;
  for (const Impl::Shot& shot : shots)
    for (int jb = shot.br.j0; !shot.br.empty() && jb <= shot.br.j1; ++jb) {
      const std::size_t row = static_cast<std::size_t>(jb) * im.nbx;
      bound_groups += im.bucket_group[row + shot.br.i1 + 1] - im.bucket_group[row + shot.br.i0];
    }
  const bool fill_first = 16 * bound_groups < 2 * std::uint64_t{ns};
  r.count.resize(ns), r.best_range_m.resize(ns), r.best_gsd_cm.resize(ns), r.first_camera.resize(ns);
  if (fill_first)
    parallel_for(4, 1, [&](std::size_t b, std::size_t e) {
      for (std::size_t a = b; a < e; ++a) {
        if (a == 0) std::fill(r.count.begin(), r.count.end(), 0u);
        if (a == 1) std::fill(r.best_range_m.begin(), r.best_range_m.end(), kInf);
        if (a == 2) std::fill(r.best_gsd_cm.begin(), r.best_gsd_cm.end(), kInf);
        if (a == 3) std::fill(r.first_camera.begin(), r.first_camera.end(), kNoCamera);
      }
    });
  // A block's slots are final once its cameras are traced (a sample has its one slot in one
  // block): the groups where a camera saw something go into the sample arrays right then, on
  // the block's thread and while they are in its caches (a serial pass over all slots
  // afterwards was a fifth of the kernel's time on bench --dem). The block's groups are walked
  // bucket row by bucket row, in slot order (a raster's bucket row is four rows of the target),
  // so that the writes to the sample arrays stream: in the order the groups were first seen
  // they went to scattered lines, a third of the block loop's own time on bench city. Slots no
  // camera saw get the defaults; samples seen once are tallied per camera (their unique area),
  // in block order afterwards, as exact sums.
  std::uint8_t* const group_seen = scratch->group_seen.data();
  // The samples of groups [g0, g1) (one bucket row of a block) that no camera saw get the
  // defaults (their scratch holds them already). Consecutive whole raster buckets (group_full 2)
  // whose four rows continue each other are written as four runs, so that a row of unseen
  // buckets is stored like a fill; group by group and scalar it cost the DEM bench, where most
  // groups stay unseen, more than the fill it replaces.
  auto write_unseen = [out_count = r.count.data(), out_range = r.best_range_m.data(), out_gsd = r.best_gsd_cm.data(),
                       out_first = r.first_camera.data(), ids = im.id.data(), full = im.group_full.data(),
                       group_seen](std::uint32_t g0, std::uint32_t g1) {
    auto fill = [&](std::size_t s, std::size_t n) {
      std::fill_n(out_count + s, n, 0u), std::fill_n(out_range + s, n, kInf);
      std::fill_n(out_gsd + s, n, kInf), std::fill_n(out_first + s, n, kNoCamera);
    };
    auto continues = [&](std::uint32_t g) {  // group g's rows start where group g - 1's end
      for (int row = 0; row < 16; row += 4)
        if (ids[std::size_t{g} * 16 + row] != ids[std::size_t{g - 1} * 16 + row] + 4) return false;
      return true;
    };
    for (std::uint32_t g = g0; g < g1;) {
      if (group_seen[g] != 0) {
        ++g;
        continue;
      }
      if (full[g] != 2) {
        for (std::size_t k = std::size_t{g} * 16; k < std::size_t{g} * 16 + 16; ++k)
          if (ids[k] != Impl::kNoSample) fill(ids[k], 1);
        ++g;
        continue;
      }
      std::uint32_t e = g + 1;
      while (e < g1 && group_seen[e] == 0 && full[e] == 2 && continues(e)) ++e;
      for (int row = 0; row < 16; row += 4) fill(ids[std::size_t{g} * 16 + row], 4 * std::size_t{e - g});
      g = e;
    }
  };
  // Blocks no camera reaches: every group unseen.
  if (!fill_first)
    parallel_for(nblocks, 1, [&](std::size_t b0, std::size_t b1) {
      for (std::size_t blk = b0; blk < b1; ++blk) {
        if (!per_block[blk].empty()) continue;
        const Impl::BucketRange b = im.block_range(blk);
        for (int jb = b.j0; jb <= b.j1; ++jb) {
          const std::size_t row = static_cast<std::size_t>(jb) * im.nbx;
          write_unseen(im.bucket_group[row + b.i0], im.bucket_group[row + b.i1 + 1]);
        }
      }
    });
  auto finish_block = [&](std::size_t blk, AccumulateSink&) {
    const std::vector<std::uint32_t>& cams = per_block[blk];  // ascending
    // Four tallies per camera, slot k adding to the (k mod 4)th: neighbouring samples mostly
    // share their first camera, and through one tally each addition waited for the one before
    // (exact sums in doubles: the order does not matter).
    std::vector<std::uint64_t> u_seen(4 * cams.size(), 0);
    std::vector<double> u_double(4 * cams.size(), 0.0);
    std::vector<ExactSum> u_area(cams.size());
    const bool in_double = im.block_area_in_double[blk] != 0;
    const Impl::BucketRange b = im.block_range(blk);
    // Every array through a local restrict pointer: through the lambda's captured references
    // each store made the compiler reload every base pointer (two loads per array per slot).
    std::uint32_t* __restrict cnt = count.data();
    std::uint32_t* __restrict fst = first.data();
    float* __restrict br2 = best_range2.data();
    float* __restrict bq = best_q.data();
    const std::uint32_t* __restrict ids = im.id.data();
    const float* __restrict areas = im.area.data();
    const std::uint32_t* __restrict cam_ids = cams.data();
    std::uint32_t* __restrict out_count = r.count.data();
    float* __restrict out_range = r.best_range_m.data();
    float* __restrict out_gsd = r.best_gsd_cm.data();
    std::uint32_t* __restrict out_first = r.first_camera.data();
    std::uint64_t* __restrict useen = u_seen.data();
    double* __restrict udouble = u_double.data();
    const double gsd_cm_per_m = im.gsd_cm_per_m, frustum_gsd_k_cm = im.frustum_gsd_k_cm;
    const std::uint8_t* __restrict group_full = im.group_full.data();
    auto finish_slots = [&](auto frustum) {
      for (int jb = b.j0; jb <= b.j1; ++jb) {
        const std::size_t row = static_cast<std::size_t>(jb) * im.nbx;
        if (!fill_first) write_unseen(im.bucket_group[row + b.i0], im.bucket_group[row + b.i1 + 1]);
        for (std::uint32_t g = im.bucket_group[row + b.i0]; g < im.bucket_group[row + b.i1 + 1]; ++g) {
          if (group_seen[g] == 0) continue;
          group_seen[g] = 0;
          const std::size_t k0 = std::size_t{g} * 16;
          if constexpr (!decltype(frustum)::value) {
            if (group_full[g] != 0) {
              alignas(64) std::uint32_t local[16];
              std::uint32_t once = finish16(ids + k0, cnt + k0, fst + k0, br2 + k0, cam_ids, gsd_cm_per_m, out_count, out_range,
                                            out_gsd, out_first, group_full[g] == 2, local);
              // The slots seen once, in slot order as below (the +0 of the others left out: the
              // same sums).
              while (once != 0) {
                const int j = std::countr_zero(once);
                once &= once - 1;
                const std::size_t k = k0 + static_cast<std::size_t>(j);
                const std::size_t tally = 4 * std::size_t{local[j]} + (k & 3);
                useen[tally] += 1;
                if (in_double) udouble[tally] += static_cast<double>(areas[k]);
                else u_area[local[j]] += areas[k];
              }
              continue;
            }
          }
          for (std::size_t k = k0; k < k0 + 16; ++k) {
            const std::uint32_t s = ids[k];
            if (s == Impl::kNoSample) continue;
            if (cnt[k] == 0) {
              out_count[s] = 0, out_range[s] = kInf, out_gsd[s] = kInf, out_first[s] = kNoCamera;
              continue;
            }
            const std::uint32_t local = fst[k];
            const std::uint32_t n = cnt[k];
            out_count[s] = n;
            const float range = std::sqrt(br2[k]);
            out_range[s] = range;
            out_first[s] = cam_ids[local];
            if constexpr (decltype(frustum)::value)
              out_gsd[s] = static_cast<float>(std::sqrt(static_cast<double>(bq[k])) * frustum_gsd_k_cm);
            else out_gsd[s] = static_cast<float>(range * gsd_cm_per_m);
            // Seen once: branch-free where the areas are summed in doubles (+0 for the others):
            // whether a sample was seen once is data, not a pattern a branch predictor learns.
            const std::uint32_t once = n == 1 ? 1u : 0u;
            const std::size_t tally = 4 * std::size_t{local} + (k & 3);
            useen[tally] += once;
            if (in_double)
              udouble[tally] += static_cast<double>(std::bit_cast<float>(std::bit_cast<std::uint32_t>(areas[k]) & (0u - once)));
            else if (once != 0) u_area[local] += areas[k];
            cnt[k] = 0, fst[k] = kNoCamera, br2[k] = kInf;  // the defaults again (Scratch)
            if constexpr (decltype(frustum)::value) bq[k] = kInf;
          }
        }
      }
    };
    if (im.opt.frustum) finish_slots(std::true_type{});
    else finish_slots(std::false_type{});
    for (std::size_t c = 0; c < cams.size(); ++c) {
      const std::uint64_t seen_once = u_seen[4 * c] + u_seen[4 * c + 1] + u_seen[4 * c + 2] + u_seen[4 * c + 3];
      if (seen_once == 0) continue;
      if (in_double) u_area[c] += (u_double[4 * c] + u_double[4 * c + 1]) + (u_double[4 * c + 2] + u_double[4 * c + 3]);
      uniques[blk].push_back({cams[c], seen_once, u_area[c]});
    }
  };
  im.for_each_block(
      shots, per_block,
      [&](std::size_t blk) {
        AccumulateSink sink;
        sink.count = count.data(), sink.best_range2 = best_range2.data(), sink.first = first.data();
        sink.area = im.area.data(), sink.tallies = &tallies[blk], sink.group_seen = group_seen;
        sink.rays_out = &block_rays[blk], sink.pairs_out = &block_pairs[blk];
        sink.best_q = best_q.empty() ? nullptr : best_q.data();
        sink.area_in_double = im.block_area_in_double[blk] != 0;
        return sink;
      },
      &progress, finish_block);

  const std::size_t nc = cameras.size();
  r.camera_seen.assign(nc, 0);
  r.camera_unique.assign(nc, 0);
  r.camera_seen_area_m2.assign(nc, 0.0);
  r.camera_unique_area_m2.assign(nc, 0.0);
  // Exact sums: the same totals whatever the thread count, and whether the target is traced
  // whole or in bands (tiled audits add the bands' totals).
  std::vector<ExactSum> seen_area(nc), unique_area(nc);
  for (std::size_t blk = 0; blk < nblocks; ++blk) {
    r.rays_cast += block_rays[blk];
    r.footprint_pairs += block_pairs[blk];
    for (const auto& t : tallies[blk]) {
      r.camera_seen[t.camera] += t.seen;
      seen_area[t.camera] += t.area_m2;
    }
    for (const auto& t : uniques[blk]) {
      r.camera_unique[t.camera] += t.seen;
      unique_area[t.camera] += t.area_m2;
    }
  }
  for (char b : below) r.cameras_below_surface += static_cast<std::uint64_t>(b);
  im.give_back(std::move(scratch));
  for (std::size_t c = 0; c < nc; ++c) {
    r.camera_seen_area_m2[c] = seen_area[c].value();
    r.camera_unique_area_m2[c] = unique_area[c].value();
  }
  r.camera_seen_area_sum = std::move(seen_area);
  r.camera_unique_area_sum = std::move(unique_area);
  return r;
}

std::uint64_t VisibilityKernel::visible_samples(const Vec3& camera, std::vector<std::uint32_t>& out) const {
  return visible_samples(camera::Pose{camera, {}}, out);
}

std::uint64_t VisibilityKernel::visible_samples(const camera::Pose& camera, std::vector<std::uint32_t>& out) const {
  const std::size_t start = out.size();
  ListSink sink{impl_->id.data(), &out};
  const std::uint64_t rays = impl_->trace_whole_camera(camera, sink);
  sort_ids(out, start);
  return rays;
}

std::uint64_t VisibilityKernel::visible_samples_unless(const Vec3& camera, const std::uint32_t* skip,
                                                       std::vector<std::uint32_t>& out) const {
  FilteredListSink sink{impl_->id.data(), skip, &out};
  return impl_->trace_whole_camera(camera::Pose{camera, {}}, sink);
}

std::uint64_t VisibilityKernel::visible_samples_unless(const Vec3& camera, const std::uint32_t* skip, const std::uint32_t* open,
                                                       std::vector<std::uint32_t>& out) const {
  BucketFilteredListSink sink{{impl_->id.data(), skip, &out}, open};
  return impl_->trace_whole_camera(camera::Pose{camera, {}}, sink);
}

std::uint64_t VisibilityKernel::visible_samples_if(const Vec3& camera, SampleFilter keep, const void* ctx,
                                                   std::vector<std::uint32_t>& out) const {
  PredicateListSink sink{impl_->id.data(), keep, ctx, &out};
  return impl_->trace_whole_camera(camera::Pose{camera, {}}, sink);
}

std::uint64_t VisibilityKernel::visible_samples_if(const Vec3& camera, SampleFilter keep, BucketFilter keep_bucket,
                                                   const void* ctx, std::vector<std::uint32_t>& out) const {
  BucketPredicateListSink sink{{impl_->id.data(), keep, ctx, &out}, keep_bucket};
  return impl_->trace_whole_camera(camera::Pose{camera, {}}, sink);
}

std::vector<std::uint32_t> VisibilityKernel::sample_buckets() const {
  const Impl& im = *impl_;
  std::vector<std::uint32_t> bucket(im.target.size(), 0);
  for (std::size_t b = 0; b + 1 < im.bucket_group.size(); ++b)
    for (std::size_t k = std::size_t{im.bucket_group[b]} * 16; k < std::size_t{im.bucket_group[b + 1]} * 16; ++k)
      if (im.id[k] != Impl::kNoSample) bucket[im.id[k]] = static_cast<std::uint32_t>(b);
  return bucket;
}

std::size_t VisibilityKernel::bucket_count() const { return impl_->bucket_group.empty() ? 0 : impl_->bucket_group.size() - 1; }

VisibleSets VisibilityKernel::visible_sets(const std::vector<Vec3>& cameras) const { return visible_sets(nadir_poses(cameras)); }

VisibleSets VisibilityKernel::visible_sets(const std::vector<camera::Pose>& cameras) const {
  std::vector<std::vector<std::uint32_t>> lists(cameras.size());
  std::vector<std::uint64_t> rays(cameras.size(), 0);
  parallel_for(cameras.size(), 1, [&](std::size_t b, std::size_t e) {
    for (std::size_t c = b; c < e; ++c) rays[c] = visible_samples(cameras[c], lists[c]);
  });
  VisibleSets vs;
  vs.offsets.assign(cameras.size() + 1, 0);
  for (std::size_t c = 0; c < cameras.size(); ++c) {
    vs.offsets[c + 1] = vs.offsets[c] + lists[c].size();
    vs.rays_cast += rays[c];
  }
  vs.ids.reserve(vs.offsets.back());
  for (auto& l : lists) {
    vs.ids.insert(vs.ids.end(), l.begin(), l.end());
    std::vector<std::uint32_t>().swap(l);
  }
  return vs;
}

RecordedRays VisibilityKernel::record_rays(const std::vector<Vec3>& cameras) const { return record_rays(nadir_poses(cameras)); }

RecordedRays VisibilityKernel::record_rays(const std::vector<camera::Pose>& cameras) const {
  const Impl& im = *impl_;
  std::vector<char> below;
  std::vector<Impl::Shot> shots;
  const auto per_block = im.cameras_per_block(cameras, shots, below);
  std::vector<std::vector<scene::RayPacket16>> packets(per_block.size());
  std::vector<std::vector<scene::PacketMask16>> masks(per_block.size());
  std::vector<std::uint64_t> rays(per_block.size(), 0);
  im.for_each_block(shots, per_block, [&](std::size_t blk) { return RecordSink{&packets[blk], &masks[blk], 0}; });
  RecordedRays rec;
  for (std::size_t blk = 0; blk < per_block.size(); ++blk) {
    if (packets[blk].empty()) continue;
    rec.chunk_begin.push_back(rec.packets.size());
    rec.packets.insert(rec.packets.end(), packets[blk].begin(), packets[blk].end());
    rec.masks.insert(rec.masks.end(), masks[blk].begin(), masks[blk].end());
  }
  rec.chunk_begin.push_back(rec.packets.size());
  for (const auto& m : rec.masks)
    for (int k = 0; k < 16; ++k) rec.rays += m.valid[k] != 0 ? 1u : 0u;
  return rec;
}

bool VisibilityKernel::uses_height_field() const { return impl_->hf != nullptr || impl_->terrain != nullptr; }

std::uint64_t VisibilityKernel::trace_recorded(RecordedRays& rec, bool height_field) const {
  const Impl& im = *impl_;
  const scene::HeightFieldOccluder* hf = height_field ? im.scene.height_field_occluder() : nullptr;
  if (height_field && !hf) throw Error(ErrorCategory::kInternal, "trace_recorded: the scene is not a pure DEM");
  const std::size_t chunks = rec.chunk_begin.empty() ? 0 : rec.chunk_begin.size() - 1;
  std::vector<std::uint64_t> hits(chunks, 0);
  parallel_for(chunks, 1, [&](std::size_t b, std::size_t e) {
    for (std::size_t c = b; c < e; ++c) {
      std::uint64_t h = 0;
      for (std::size_t p = rec.chunk_begin[c]; p < rec.chunk_begin[c + 1]; ++p) {
        scene::RayPacket16 packet = rec.packets[p];  // fresh tfar each run
        if (hf) hf->occluded16(rec.masks[p], packet);
        else im.scene.occluded16(rec.masks[p], packet, true);
        for (int k = 0; k < 16; ++k) h += (rec.masks[p].valid[k] != 0 && packet.tfar[k] == -kInf) ? 1u : 0u;
      }
      hits[c] = h;
    }
  });
  std::uint64_t total = 0;
  for (auto h : hits) total += h;
  return total;
}

}  // namespace vantage::coverage
