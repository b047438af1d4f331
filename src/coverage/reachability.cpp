#include "vantage/coverage/reachability.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "vantage/core/error.hpp"
#include "vantage/core/parallel.hpp"
#include "vantage/core/rng.hpp"

namespace vantage::coverage {

namespace {

// The kernel's lift of a ray origin off its surface (visibility.cpp kSurfaceOffsetM): far above
// float rounding, far below any sampling resolution.
constexpr double kLiftM = 0.01;
constexpr std::size_t kChunk = 256;  // samples per parallel work item (fixed: results do not depend on threads)
// The golden angle: successive directions of the spiral are this far apart in azimuth, which
// spreads any number of them evenly (Vogel's spiral; Keinert et al. 2015, "Spherical Fibonacci Mapping").
const double kGoldenAngle = M_PI * (3.0 - std::sqrt(5.0));

// The spiral's polar and azimuth angles as cosines and sines: a sample's turn is then one sincos
// and a rotation, not a sincos per direction (`vantage bench --reach`: 4.6x the bare Embree
// time with one per direction, 1.5x without).
struct Spiral {
  std::vector<double> cos_theta, sin_theta, cos_phi, sin_phi;
};

// Direction k of n at cos θ_k = 1 − k/(n − 1) · (1 − cos θ_max), from the normal itself to the
// limit: equal steps of cos θ are equal solid angles, so each direction stands for about the same
// share of the cone. The normal is one of them: a point with nothing above it along its normal
// (a raster cell at the bottom of a narrow slot) is reachable from straight over it, however
// small the opening.
Spiral spiral(const ReachabilityOptions& o) {
  Spiral s;
  const double c_max = std::cos(o.max_incidence_deg * M_PI / 180.0);
  for (int k = 0; k < o.rays; ++k) {
    const double c = o.rays == 1 ? 1.0 : 1.0 - static_cast<double>(k) / (o.rays - 1) * (1.0 - c_max);
    s.cos_theta.push_back(c);
    s.sin_theta.push_back(std::sqrt(std::max(0.0, 1.0 - c * c)));
    s.cos_phi.push_back(std::cos(k * kGoldenAngle));
    s.sin_phi.push_back(std::sin(k * kGoldenAngle));
  }
  return s;
}

// The turn of sample `key`'s spiral about its normal, radians in [0, 2π).
double turn_of(std::uint64_t key, std::uint64_t seed) {
  const std::uint64_t h = mix64(key ^ mix64(seed + 0x9E3779B97F4A7C15ULL));
  return static_cast<double>(h >> 11) * 0x1p-53 * 2.0 * M_PI;
}

void directions(const Vec3& n, double turn, const Spiral& sp, std::vector<Vec3>& out) {
  const Vec3 a = std::fabs(n.z()) < 0.9 ? Vec3::UnitZ() : Vec3::UnitX();
  const Vec3 t1 = a.cross(n).normalized(), t2 = n.cross(t1);
  const double ct = std::cos(turn), st = std::sin(turn);
  out.clear();
  for (std::size_t k = 0; k < sp.cos_phi.size(); ++k) {
    const double c = sp.cos_phi[k] * ct - sp.sin_phi[k] * st, s = sp.sin_phi[k] * ct + sp.cos_phi[k] * st;  // of phi + turn
    out.push_back(sp.sin_theta[k] * (c * t1 + s * t2) + sp.cos_theta[k] * n);
  }
}

void reset_packet(scene::RayPacket16& p) {
  for (int k = 0; k < 16; ++k) {
    p.tnear[k] = 0.0f, p.time[k] = 0.0f, p.mask[k] = 0xFFFFFFFFu, p.flags[k] = 0;
    p.id[k] = static_cast<std::uint32_t>(k);
  }
}

// The packets a chunk traced, for RecordedRays.
struct ChunkRecord {
  std::vector<scene::RayPacket16> packets;
  std::vector<scene::PacketMask16> masks;
  void add(const scene::PacketMask16& m, const scene::RayPacket16& p) { masks.push_back(m), packets.push_back(p); }
};

// Whether one of `dirs` from `origin` (float frame) counts; adds the rays traced to `rays`.
bool reaches(const scene::Scene& scene, const Vec3& origin, const std::vector<Vec3>& dirs, const ReachabilityOptions& o,
             double floor_z, std::uint64_t& rays, ChunkRecord* record) {
  scene::RayPacket16 out, down;
  scene::PacketMask16 mask, below;
  reset_packet(out), reset_packet(down);
  const float kHit = -std::numeric_limits<float>::infinity();
  for (std::size_t k0 = 0; k0 < dirs.size(); k0 += 16) {
    const std::size_t m = std::min<std::size_t>(16, dirs.size() - k0);
    for (std::size_t k = 0; k < 16; ++k) {
      mask.valid[k] = k < m ? -1 : 0;
      const Vec3& d = dirs[k0 + std::min(k, m - 1)];
      out.org_x[k] = static_cast<float>(origin.x()), out.org_y[k] = static_cast<float>(origin.y());
      out.org_z[k] = static_cast<float>(origin.z());
      out.dir_x[k] = static_cast<float>(d.x()), out.dir_y[k] = static_cast<float>(d.y()),
      out.dir_z[k] = static_cast<float>(d.z());
      out.tfar[k] = static_cast<float>(o.dmax_m);
    }
    if (record) record->add(mask, out);
    scene.occluded16(mask, out, false);
    rays += m;
    // The ends of the clear rays: above the lowest ground, and nothing within zmin below them.
    bool any = false;
    for (std::size_t k = 0; k < 16; ++k) {
      const Vec3 end = origin + o.dmax_m * dirs[k0 + std::min(k, m - 1)];
      const bool clear = k < m && out.tfar[k] != kHit && end.z() >= floor_z + o.zmin_m;
      below.valid[k] = clear ? -1 : 0;
      down.org_x[k] = static_cast<float>(end.x()), down.org_y[k] = static_cast<float>(end.y());
      down.org_z[k] = static_cast<float>(end.z());
      down.dir_x[k] = 0.0f, down.dir_y[k] = 0.0f, down.dir_z[k] = -1.0f;
      down.tfar[k] = static_cast<float>(o.zmin_m);
      if (clear) any = true, rays += o.zmin_m > 0 ? 1 : 0;
    }
    if (!any) continue;
    if (!(o.zmin_m > 0)) return true;
    if (record) record->add(below, down);
    scene.occluded16(below, down, false);
    for (std::size_t k = 0; k < 16; ++k)
      if (below.valid[k] && down.tfar[k] != kHit) return true;
  }
  return false;
}

}  // namespace

const char* reach_name(Reach r) {
  switch (r) {
    case Reach::kSeen: return "seen";
    case Reach::kMissed: return "missed";
    case Reach::kUnreachable: return "unreachable";
  }
  return "?";
}

void ReachabilityOptions::validate() const {
  if (rays < 1) throw_usage_error("`reach_rays` must be at least 1 direction per sample");
  if (!(zmin_m >= 0.0) || !std::isfinite(zmin_m)) throw_usage_error("`reach_zmin` must be a height of zero or more metres");
  if (!(max_incidence_deg > 0.0 && max_incidence_deg <= 90.0))
    throw_usage_error("`reach_incidence` must be an angle in (0, 90] degrees");
  if (!(dmax_m > 0.0) || !std::isfinite(dmax_m)) throw_usage_error("`recon_dmax` must be a positive distance in metres");
}

std::uint64_t reach_key(const Target& t, std::size_t s) {
  if (t.is_raster() && s < t.cell.size() && t.cell[s] >= 0)
    return static_cast<std::uint64_t>(t.row0) * static_cast<std::uint64_t>(t.nx) + static_cast<std::uint64_t>(t.cell[s]);
  return s;
}

std::vector<Vec3> reach_directions(const Vec3& n, std::uint64_t key, const ReachabilityOptions& options) {
  std::vector<Vec3> out;
  directions(n.normalized(), turn_of(key, options.seed), spiral(options), out);
  return out;
}

ReachabilityAccumulator::ReachabilityAccumulator(const ReachabilityOptions& options) : options_(options) { options_.validate(); }

std::vector<Reach> ReachabilityAccumulator::add(const scene::Scene& scene, const Target& t,
                                                std::span<const std::uint32_t> count) {
  std::vector<std::uint8_t> seen(count.size());
  for (std::size_t s = 0; s < count.size(); ++s) seen[s] = count[s] > 0 ? 1 : 0;
  return add(scene, t, seen);
}

std::vector<Reach> ReachabilityAccumulator::add(const scene::Scene& scene, const Target& t, const std::vector<std::uint8_t>& seen,
                                                RecordedRays* record) {
  const std::size_t ns = t.size();
  if (seen.size() != ns) throw Error(ErrorCategory::kInternal, "reachability: a seen flag per sample needed");
  std::vector<Reach> out(ns, Reach::kSeen);
  const Spiral sp = spiral(options_);
  const Vec3 origin = scene.origin();
  // No viewpoint below the lowest geometry: beyond a mesh's edge a ray could otherwise end in the
  // void under the ground's level, over nothing.
  const double floor_z = scene.bounds().min.z() - origin.z();
  const std::size_t chunks = (ns + kChunk - 1) / kChunk;
  std::vector<std::uint64_t> rays(chunks, 0);
  std::vector<ChunkRecord> records(record ? chunks : 0);
  parallel_for(ns, kChunk, [&](std::size_t b, std::size_t e) {
    std::vector<Vec3> dirs;
    std::uint64_t& r = rays[b / kChunk];
    for (std::size_t s = b; s < e; ++s) {
      if (seen[s]) continue;
      const Vec3 n = Vec3(t.nx_[s], t.ny_[s], t.nz_[s]).normalized();
      directions(n, turn_of(reach_key(t, s), options_.seed), sp, dirs);
      const Vec3 p = Vec3(t.x[s], t.y[s], t.z[s]) - origin + kLiftM * n;
      out[s] = reaches(scene, p, dirs, options_, floor_z, r, record ? &records[b / kChunk] : nullptr) ? Reach::kMissed
                                                                                                      : Reach::kUnreachable;
    }
  });
  for (std::size_t s = 0; s < ns; ++s) {
    if (out[s] == Reach::kSeen) continue;
    ++unseen_samples_;
    if (out[s] == Reach::kUnreachable) unreachable_ += t.area_m2[s], ++unreachable_samples_;
    else missed_ += t.area_m2[s];
  }
  for (const std::uint64_t r : rays) rays_ += r;
  if (record && record->chunk_begin.empty()) record->chunk_begin.push_back(0);  // chunk c: [begin[c], begin[c + 1])
  for (std::size_t c = 0; c < records.size(); ++c) {
    record->packets.insert(record->packets.end(), records[c].packets.begin(), records[c].packets.end());
    record->masks.insert(record->masks.end(), records[c].masks.begin(), records[c].masks.end());
    record->rays += rays[c];
    record->chunk_begin.push_back(record->packets.size());
  }
  return out;
}

Reachability ReachabilityAccumulator::result() const {
  Reachability r;
  r.options = options_;
  ExactSum unseen = unreachable_;
  unseen += missed_;
  r.unseen_area_m2 = unseen.value();
  r.unreachable_area_m2 = unreachable_.value();
  r.missed_area_m2 = missed_.value();
  r.unseen_samples = unseen_samples_;
  r.unreachable_samples = unreachable_samples_;
  r.rays_traced = rays_;
  return r;
}

}  // namespace vantage::coverage
