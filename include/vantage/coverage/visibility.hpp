#pragma once
/// The visibility kernel (the hot path): which target samples each camera position sees, with
/// occlusion, by batched Embree occlusion rays. Never loops over all (sample, camera) pairs:
/// samples are indexed in 4×4-cell buckets and each camera visits only the buckets inside its
/// footprint bound; surviving rays are traced 16 at a time with the COHERENT flag.
#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <vector>

#include "vantage/camera/cone.hpp"
#include "vantage/camera/frustum.hpp"
#include "vantage/core/budget.hpp"
#include "vantage/coverage/result.hpp"
#include "vantage/coverage/target.hpp"
#include "vantage/scene/ray_packet.hpp"
#include "vantage/scene/scene.hpp"

namespace vantage::coverage {

/// The four criteria of DESIGN.md's coverage model.
struct VisibilityOptions {
  camera::ConeCamera cone;  ///< 1. field of view (the paper's downward cone)
  /// 1. when set, every camera's field of view is this frustum at the camera's pose instead of
  /// the cone; GSD then comes from its pixel pitch and focal length (not `optics`), per sample
  /// from the range and incidence (FrustumCamera::gsd_cm).
  std::optional<camera::FrustumCamera> frustum;
  double max_incidence_deg = 90.0;  ///< 2. facing: angle between normal and view ray < this
  double max_range_m = INFINITY;    ///< 4. slant range limit (m)
  double max_gsd_cm = INFINITY;     ///< 4. GSD limit (cm), with `optics`
  camera::Optics optics;            ///< for GSD = range · pitch / focal
  /// 3. on a pure-DEM scene, trace occlusion with the exact height-field walk
  /// (scene::HeightFieldOccluder: the same triangles as Embree's grid) instead of Embree; with
  /// buildings on one DEM, the walk for the DEM and Embree for the meshes alone.
  /// Results differ only on rays grazing the surface (< 1 mm; none in the tests and benchmarks).
  /// On by default: faster than Embree on terrain (README, bench --dem); off forces Embree.
  bool height_field_walk = true;
  /// With height_field_walk: rays the quick slope test leaves open are walked on DEMs of at least
  /// this many cells, handed to Embree on smaller ones (whose BVH stays in cache, where Embree's
  /// coherent packets beat the walk; README "Height fields" has the measurements).
  std::size_t walk_from_cells = 2'000'000;
  /// The budget of every call of a kernel built with these options: checked once per
  /// (block, camera) while tracing and between passes of the index build; past it the call
  /// throws (Budget::check). Unlimited by default.
  Budget budget;
  /// Throws a usage error naming the option that is out of range.
  void validate() const;
};

/// Per-camera visible sets in CSR form: samples of camera c are ids[offsets[c] .. offsets[c+1]),
/// ascending.
struct VisibleSets {
  std::vector<std::uint64_t> offsets;
  std::vector<std::uint32_t> ids;
  std::uint64_t rays_cast = 0;
  std::size_t cameras() const { return offsets.empty() ? 0 : offsets.size() - 1; }
};

/// The rays accumulate() traces, in its order, for the benchmark's bare-Embree comparison.
struct RecordedRays {
  std::vector<scene::RayPacket16> packets;
  std::vector<scene::PacketMask16> masks;
  std::vector<std::size_t> chunk_begin;  ///< packets of one parallel work item are contiguous
  std::uint64_t rays = 0;
};

class VisibilityKernel {
 public:
  /// Builds the bucket index over `target` (O(samples)). Scene and target must outlive the kernel.
  VisibilityKernel(const scene::Scene& scene, const Target& target, const VisibilityOptions& options);
  ~VisibilityKernel();
  VisibilityKernel(const VisibilityKernel&) = delete;
  VisibilityKernel& operator=(const VisibilityKernel&) = delete;

  /// Coverage of all camera positions: per-sample counts, best GSD/range, per-camera seen and
  /// unique areas. Parallel over sample blocks; identical results on 1 or N threads.
  /// `progress`, when set, is called from worker threads with the fraction of work done (0..1)
  /// after each block; it must be thread-safe and cheap.
  CoverageResult accumulate(const std::vector<Vec3>& cameras, const std::function<void(double)>& progress = {}) const;
  /// accumulate() for posed cameras: with a frustum each camera looks along its attitude
  /// (the Vec3 overloads pose every camera at nadir, heading north); the cone ignores attitudes.
  CoverageResult accumulate(const std::vector<camera::Pose>& cameras, const std::function<void(double)>& progress = {}) const;

  /// Samples seen from one camera position, ascending, appended to `out`; returns rays traced.
  /// Sequential and thread-safe: callers parallelise over cameras.
  std::uint64_t visible_samples(const Vec3& camera, std::vector<std::uint32_t>& out) const;
  /// visible_samples for a posed camera.
  std::uint64_t visible_samples(const camera::Pose& camera, std::vector<std::uint32_t>& out) const;

  /// visible_samples restricted to the samples s with skip[s] == 0 (`skip` is indexed by target
  /// sample, size target().size()); the others are dropped before any ray is traced. Seen ids
  /// are appended to `out` unsorted; returns rays traced. For incremental coverage, where only
  /// samples no other camera sees can change the covered area. Sequential and thread-safe.
  std::uint64_t visible_samples_unless(const Vec3& camera, const std::uint32_t* skip, std::vector<std::uint32_t>& out) const;
  /// visible_samples_unless that also skips whole buckets: `open[b]` (indexed by bucket, see
  /// sample_buckets()) is 0 only when every sample of bucket b has skip != 0; such buckets are
  /// not even culled. Same result as the overload without it. Sequential and thread-safe.
  std::uint64_t visible_samples_unless(const Vec3& camera, const std::uint32_t* skip, const std::uint32_t* open,
                                       std::vector<std::uint32_t>& out) const;

  /// Decides whether an in-cone sample gets its occlusion ray: called with the sample's target
  /// index and its squared slant range to the camera (m², single precision) after the cone,
  /// facing and range tests. Must be thread-safe for concurrent calls.
  using SampleFilter = bool (*)(const void* ctx, std::uint32_t sample, float range2_m2);

  /// visible_samples restricted to the samples `keep(ctx, …)` accepts; the others cost no ray.
  /// Seen ids are appended to `out` unsorted; returns rays traced. One indirect call per in-cone
  /// sample. Sequential and thread-safe.
  std::uint64_t visible_samples_if(const Vec3& camera, SampleFilter keep, const void* ctx, std::vector<std::uint32_t>& out) const;

  /// Decides whether a bucket inside the footprint bound is worth culling at all: called with
  /// the bucket's index (see sample_buckets()) and a lower bound of the squared slant range
  /// (m², single precision) from the camera to every sample of the bucket. Returning false
  /// must mean the SampleFilter would reject each of them: the bucket is then skipped whole.
  /// Must be thread-safe for concurrent calls.
  using BucketFilter = bool (*)(const void* ctx, std::uint32_t bucket, float min_range2_m2);

  /// visible_samples_if that first asks `keep_bucket` per bucket (once per bucket of the
  /// footprint bound, before its cone test): a filter whose decision has a bound per bucket
  /// skips whole buckets of samples it would reject. Same result as visible_samples_if with
  /// `keep` alone when keep_bucket honours its contract. Sequential and thread-safe.
  std::uint64_t visible_samples_if(const Vec3& camera, SampleFilter keep, BucketFilter keep_bucket, const void* ctx,
                                   std::vector<std::uint32_t>& out) const;

  /// The bucket of each target sample (indexed by sample, values < bucket_count()): the units
  /// a BucketFilter is asked about. O(samples), allocates.
  std::vector<std::uint32_t> sample_buckets() const;
  /// Number of buckets of the sample index.
  std::size_t bucket_count() const;

  /// visible_samples for many cameras, in parallel, as CSR.
  VisibleSets visible_sets(const std::vector<Vec3>& cameras) const;
  /// visible_sets for posed cameras.
  VisibleSets visible_sets(const std::vector<camera::Pose>& cameras) const;

  /// True when the camera is under the scene's top surface (inside a building or the ground):
  /// such a camera sees nothing.
  bool below_surface(const Vec3& camera) const;

  /// Benchmark support: the exact packets accumulate() would trace, in the same order.
  RecordedRays record_rays(const std::vector<Vec3>& cameras) const;
  /// record_rays for posed cameras.
  RecordedRays record_rays(const std::vector<camera::Pose>& cameras) const;
  /// Benchmark support: traces recorded packets with bare occluded16 calls (no culling, no
  /// bookkeeping), parallel over the same work items; returns the number of occluded rays.
  /// `height_field` traces them with the scene's HeightFieldOccluder instead of Embree (throws
  /// vantage::Error when the scene has none).
  std::uint64_t trace_recorded(RecordedRays& rays, bool height_field = false) const;
  /// True when occlusion goes through the height-field walk (height_field_walk on, and a pure-DEM
  /// scene, or buildings on one DEM: then the walk answers the DEM and Embree the meshes).
  bool uses_height_field() const;

  const Target& target() const;
  const VisibilityOptions& options() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace vantage::coverage
