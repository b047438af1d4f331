#include "vantage/coverage/reconstruction.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <bit>
#include <limits>
#include <unordered_map>

#include "vantage/core/error.hpp"
#include "vantage/core/exact_sum.hpp"
#include "vantage/core/parallel.hpp"

namespace vantage::coverage {

namespace {

// Areas are summed as integers of 2⁻²⁴ m² (a float area times a power of two, rounded once per
// term): integer sums do not depend on their order, so bands, chunks and threads may add them
// in any order. Range ±5.5e11 m².
constexpr double kAreaUnit = 0x1p24;
std::int64_t fixed_area(float a) { return std::llround(static_cast<double>(a) * kAreaUnit); }
double area_of(std::int64_t f) { return static_cast<double>(f) / kAreaUnit; }

constexpr std::size_t kChunk = 2048;  // samples per parallel work item (fixed: results do not depend on threads)
// Direction bins of the bound: 8 azimuth sectors around the normal × 3 rings off it.
constexpr int kAzimuthBins = 8;
constexpr double kRingLimitsDeg[] = {15.0, 35.0};
constexpr int kBins = kAzimuthBins * 3;
// A chunk's pair areas go into a dense matrix over the cameras it sees up to this many cameras
// (8 MB of int64), into a hash map beyond.
constexpr std::size_t kDenseCameras = 1024;

double sigmoid(double x, double x0, double k) { return 1.0 / (1.0 + std::exp(-k * (x - x0))); }

// σ(α; α₀, k₀) · (1 − σ(α; α₁, k₁)) tabulated on c = cos α at kTableSteps intervals over [−1, 1]
// and interpolated linearly: a pair then costs a dot product and a lookup instead of acos and
// two exp (issue 27's speed target). Measured against the formula on 400 000 angles per range:
// absolute error ≤ 3.7e-7 for α ≥ 2°, ≤ 7.8e-6 for 0.5–2° and ≤ 1.2e-4 below 0.5°, where the
// term's slope in c grows as 1/sin α and the term itself is ~0.002 (σ(0; π/16, 32)).
constexpr int kTableSteps = 1 << 16;

// One view of a sample.
struct View {
  Vec3 d;                    // unit, sample -> camera
  double range_term;         // 1 − l/d_max
  double cos_theta, gsd_cm;  // incidence cosine, GSD of the view
  std::uint32_t camera;
  std::uint32_t local;  // the camera's index in the chunk's camera list
  int bin;              // direction bin (only set when the sample is bounded)
};

// Two unit vectors orthogonal to n (a fixed choice per normal: the bins are the same in every band).
void tangent_frame(const Vec3& n, Vec3& t1, Vec3& t2) {
  const Vec3 a = std::fabs(n.z()) < 0.9 ? Vec3::UnitZ() : Vec3::UnitX();
  t1 = a.cross(n).normalized();
  t2 = n.cross(t1);
}

// The ring by the angle off the normal (comparisons of cosines) and the 45° azimuth sector by
// the signs and sizes of the tangent components (no trigonometry).
int direction_bin(const Vec3& d, const Vec3& n, const Vec3& t1, const Vec3& t2) {
  static const double cos_ring0 = std::cos(kRingLimitsDeg[0] * M_PI / 180.0),
                      cos_ring1 = std::cos(kRingLimitsDeg[1] * M_PI / 180.0);
  const double c = d.dot(n);
  const int ring = c > cos_ring0 ? 0 : c > cos_ring1 ? 1 : 2;
  const double u = d.dot(t1), v = d.dot(t2);
  const int quadrant = u >= 0 ? (v >= 0 ? 0 : 3) : (v >= 0 ? 1 : 2);
  // Within a quadrant, the first half is nearer its starting axis (0: +u, 1: +v, 2: −u, 3: −v).
  const bool first_half = (quadrant % 2 == 0) ? std::fabs(u) > std::fabs(v) : std::fabs(v) > std::fabs(u);
  return ring * kAzimuthBins + 2 * quadrant + (first_half ? 0 : 1);
}

// Keeps `k` of the views: round-robin over the direction bins, the best score first in each
// (ties by camera), then in camera order again.
void bound_views(std::vector<View>& views, std::size_t k, std::vector<View>& scratch) {
  std::sort(views.begin(), views.end(), [](const View& a, const View& b) {
    if (a.bin != b.bin) return a.bin < b.bin;
    const double sa = a.range_term * a.cos_theta, sb = b.range_term * b.cos_theta;
    if (sa != sb) return sa > sb;
    return a.camera < b.camera;
  });
  std::array<std::size_t, kBins + 1> start{};
  for (const View& v : views) ++start[static_cast<std::size_t>(v.bin) + 1];
  for (int b = 0; b < kBins; ++b) start[b + 1] += start[b];
  scratch.clear();
  for (std::size_t round = 0; scratch.size() < k; ++round)
    for (int b = 0; b < kBins && scratch.size() < k; ++b)
      if (start[b] + round < start[b + 1]) scratch.push_back(views[start[b] + round]);
  std::sort(scratch.begin(), scratch.end(), [](const View& a, const View& b) { return a.camera < b.camera; });
  views.swap(scratch);
}

// The kept views of one sample as arrays, in camera order, for the pair loop.
struct ViewArrays {
  std::vector<double> dx, dy, dz, range_term, cos_theta, gsd_cm;
  std::vector<std::uint32_t> camera, local;
  void assign(const std::vector<View>& views) {
    const std::size_t k = views.size();
    for (auto* v : {&dx, &dy, &dz, &range_term, &cos_theta, &gsd_cm}) v->resize(k);
    camera.resize(k), local.resize(k);
    for (std::size_t i = 0; i < k; ++i) {
      const View& w = views[i];
      dx[i] = w.d.x(), dy[i] = w.d.y(), dz[i] = w.d.z();
      range_term[i] = w.range_term, cos_theta[i] = w.cos_theta, gsd_cm[i] = w.gsd_cm;
      camera[i] = w.camera, local[i] = w.local;
    }
  }
};

// The view graph's link test on a pair: parallax band (as cosines) and GSD ratio².
struct PairLimits {
  double link_c_hi = 1.0, link_c_lo = -1.0, ratio2 = 4.0;
};

// The pairs (i, j > i) of one view i: per j its term of q and whether it links the two cameras,
// and over the row the least cos α and the least tri_error².
struct PairRow {
  std::vector<double> w;
  std::vector<std::uint8_t> link;
  double c_min = 1.0, tri2 = INFINITY;
  void resize(std::size_t n) { w.resize(n), link.resize(n); }
};

// One row of pairs over the views as arrays, without branches: the same operations in the same
// order per pair as the loop over View structs it replaced (the same values bit for bit, bench
// --recon's samples_hash; -ffp-contract=off: no fused multiply-adds on any clone). The sum of q
// stays with the caller, in pair order. GCC does not vectorise it under -frounding-math (the
// build's CGAL flag): the clones buy wider scalar code only.
__attribute__((target_clones("avx512f", "avx2", "default"))) void pair_terms(
    const double* __restrict dx, const double* __restrict dy, const double* __restrict dz, const double* __restrict rt,
    const double* __restrict ct, const double* __restrict g, std::size_t n, double ax, double ay, double az, double ar,
    double act, double ag, const float* __restrict table, double link_c_hi, double link_c_lo, double ratio2, double* __restrict w,
    std::uint8_t* __restrict link, double* c_min_out, double* tri2_out) {
  double c_min = 1.0, tri2 = INFINITY;
  for (std::size_t j = 0; j < n; ++j) {
    const double c = std::min(std::max(ax * dx[j] + ay * dy[j] + az * dz[j], -1.0), 1.0);  // std::clamp's value
    // The table on cos α (kTableSteps), interpolated linearly.
    const double u = (c + 1.0) * (0.5 * kTableSteps);
    const int i = std::min(static_cast<int>(u), kTableSteps - 1);
    const double f = u - i;
    const float t0 = table[i], t1 = table[i + 1];
    const double term = static_cast<double>(t0) + f * static_cast<double>(t1 - t0);
    w[j] = term * std::min(ar, rt[j]) * std::min(act, ct[j]);
    c_min = c < c_min ? c : c_min;
    const double worse = std::max(ag, g[j]), finer = std::min(ag, g[j]);
    const double sin2 = 1.0 - c * c;
    const bool open = sin2 > 0.0;
    const double q2 = worse * worse / (open ? sin2 : 1.0);
    const double t2 = open ? q2 : INFINITY;
    tri2 = t2 < tri2 ? t2 : tri2;
    link[j] = static_cast<std::uint8_t>((c <= link_c_hi) & (c >= link_c_lo) & (worse * worse <= ratio2 * finer * finer));
  }
  *c_min_out = c_min, *tri2_out = tri2;
}

void pair_row(const ViewArrays& v, std::size_t i, const PairLimits& lim, const float* table, PairRow& row) {
  const std::size_t j0 = i + 1, n = v.dx.size() - j0;
  pair_terms(v.dx.data() + j0, v.dy.data() + j0, v.dz.data() + j0, v.range_term.data() + j0, v.cos_theta.data() + j0,
             v.gsd_cm.data() + j0, n, v.dx[i], v.dy[i], v.dz[i], v.range_term[i], v.cos_theta[i], v.gsd_cm[i], table,
             lim.link_c_hi, lim.link_c_lo, lim.ratio2, row.w.data(), row.link.data(), &row.c_min, &row.tri2);
}

// A (value, area) pair of non-negative floats as one integer whose order is the pairs' order
// (the bits of a non-negative float sort as the float does): the quantiles then sort integers.
std::uint64_t area_key(float value, float area) {
  return static_cast<std::uint64_t>(std::bit_cast<std::uint32_t>(value)) << 32 | std::bit_cast<std::uint32_t>(area);
}
float key_value(std::uint64_t key) { return std::bit_cast<float>(static_cast<std::uint32_t>(key >> 32)); }
float key_area(std::uint64_t key) { return std::bit_cast<float>(static_cast<std::uint32_t>(key & 0xffffffffu)); }

// LSD radix sort of 64-bit keys in 16-bit digits, digits that are the same in every key
// skipped: the quantiles' sort (std::sort of the float pairs was a sixth of the pass).
void sort_keys(std::vector<std::uint64_t>& keys) {
  constexpr int kDigitBits = 16;
  constexpr std::size_t kDigits = std::size_t{1} << kDigitBits;
  std::vector<std::uint64_t> other(keys.size());
  std::vector<std::uint32_t> count(kDigits);
  for (int shift = 0; shift < 64; shift += kDigitBits) {
    std::fill(count.begin(), count.end(), 0u);
    for (const std::uint64_t k : keys) ++count[(k >> shift) & (kDigits - 1)];
    if (count[(keys.front() >> shift) & (kDigits - 1)] == keys.size()) continue;  // one digit value: already in order
    std::uint32_t sum = 0;
    for (auto& c : count) {
      const std::uint32_t n = c;
      c = sum;
      sum += n;
    }
    for (const std::uint64_t k : keys) other[count[(k >> shift) & (kDigits - 1)]++] = k;
    keys.swap(other);
  }
}

// What one chunk of samples adds to the totals.
struct ChunkTotals {
  std::vector<std::pair<std::uint64_t, std::int64_t>> pairs;  // sorted by key
  std::array<std::int64_t, 6> views{};
  std::size_t over_bound = 0;
};

// The per-camera slant range a sample counts within: the same test for the views and the camera areas.
bool within(const Vec3& camera, const Vec3& s, double dmax_m, double& range_m) {
  range_m = (camera - s).norm();
  return range_m < dmax_m;
}

}  // namespace

void ReconstructionOptions::validate() const {
  if (!(dmax_m > 0.0) || !std::isfinite(dmax_m)) throw_usage_error("`recon_dmax` must be a positive distance in metres");
  if (!std::isfinite(target) || target < 0.0) throw_usage_error("`recon_target` must be zero or positive");
  const auto& c = constants;
  if (!(c.alpha0_rad > 0 && c.alpha1_rad > c.alpha0_rad && c.alpha1_rad < M_PI && c.k0 > 0 && c.k1 > 0))
    throw_usage_error("the reconstructability constants need 0 < alpha0 < alpha1 < pi and positive slopes k0, k1");
  if (max_views < 2) throw_usage_error("the reconstructability bound \"max_views\" must be at least 2");
  if (!(link_min_parallax_deg >= 0 && link_max_parallax_deg > link_min_parallax_deg && link_max_parallax_deg <= 180))
    throw_usage_error("the view graph's parallax band needs 0 <= min < max <= 180 degrees");
  if (!(link_max_gsd_ratio >= 1) || !(link_min_overlap >= 0 && link_min_overlap <= 1) || !(link_min_area_m2 >= 0))
    throw_usage_error("the view graph needs a GSD ratio >= 1, an overlap share in [0, 1] and a non-negative area");
}

double default_reconstruction_dmax(const scene::Scene& scene, const std::vector<camera::Pose>& cameras,
                                   const VisibilityOptions& visibility) {
  std::vector<double> ranges;
  ranges.reserve(cameras.size());
  for (const auto& c : cameras) {
    const auto hit = scene.top_surface(c.position.x(), c.position.y());
    if (!hit) continue;
    const double h = c.position.z() - hit->position.z();
    if (!(h > 0.0)) continue;
    double cos_off = 1.0;
    if (visibility.frustum) cos_off = std::max(0.5, -camera::axes_of(c).forward.z());  // at most 60° off nadir
    ranges.push_back(h / cos_off);
  }
  if (ranges.empty()) return 0.0;
  const auto mid = ranges.begin() + static_cast<std::ptrdiff_t>(ranges.size() / 2);
  std::nth_element(ranges.begin(), mid, ranges.end());
  double median = *mid;
  if (ranges.size() % 2 == 0) median = 0.5 * (median + *std::max_element(ranges.begin(), mid));
  return 2.0 * median;
}

ReconstructionAccumulator::ReconstructionAccumulator(std::vector<camera::Pose> cameras, const VisibilityOptions& visibility,
                                                     const ReconstructionOptions& options)
    : cameras_(std::move(cameras)), visibility_(visibility), options_(options) {
  options_.validate();
  axes_.reserve(cameras_.size());
  for (const auto& c : cameras_) axes_.push_back(camera::axes_of(c));
  camera_area_fixed_.assign(cameras_.size(), 0);
  const auto& k = options_.constants;
  angle_term_.resize(kTableSteps + 1);
  for (int i = 0; i <= kTableSteps; ++i) {
    const double alpha = std::acos(std::clamp(-1.0 + 2.0 * i / kTableSteps, -1.0, 1.0));
    angle_term_[static_cast<std::size_t>(i)] =
        static_cast<float>(sigmoid(alpha, k.alpha0_rad, k.k0) * (1.0 - sigmoid(alpha, k.alpha1_rad, k.k1)));
  }
}

SampleReconstruction ReconstructionAccumulator::add(const scene::Scene& scene, const Target& band) {
  const VisibilityKernel kernel(scene, band, visibility_);
  return add(band, kernel.visible_sets(cameras_));
}

SampleReconstruction ReconstructionAccumulator::add(const Target& t, const VisibleSets& sets) {
  const std::size_t ns = t.size(), nc = cameras_.size();
  if (sets.cameras() != nc) throw Error(ErrorCategory::kInternal, "reconstructability: visible sets of other cameras");
  const double dmax = options_.dmax_m;
  const auto sample_at = [&](std::size_t s) { return Vec3(t.x[s], t.y[s], t.z[s]); };
  // Per camera: the area it sees within d_max (each camera its own slot).
  parallel_for(nc, 64, [&](std::size_t b, std::size_t e) {
    for (std::size_t c = b; c < e; ++c) {
      std::int64_t a = 0;
      double l = 0;
      for (std::uint64_t k = sets.offsets[c]; k < sets.offsets[c + 1]; ++k)
        if (within(cameras_[c].position, sample_at(sets.ids[k]), dmax, l)) a += fixed_area(t.area_m2[sets.ids[k]]);
      camera_area_fixed_[c] += a;
    }
  });
  SampleReconstruction out;
  out.recon.assign(ns, 0.0f);
  out.parallax_deg.assign(ns, 0.0f);
  out.tri_error_cm.assign(ns, NAN);
  out.views.assign(ns, 0);
  PairLimits lim;
  // The view graph's parallax band as cosines (c = cos α decreases with α).
  lim.link_c_hi = std::cos(options_.link_min_parallax_deg * M_PI / 180.0);
  lim.link_c_lo = std::cos(options_.link_max_parallax_deg * M_PI / 180.0);
  lim.ratio2 = options_.link_max_gsd_ratio * options_.link_max_gsd_ratio;
  const std::size_t chunks = (ns + kChunk - 1) / kChunk;
  std::vector<ChunkTotals> totals(chunks);
  parallel_for(ns, kChunk, [&](std::size_t b, std::size_t e) {
    ChunkTotals& tot = totals[b / kChunk];
    // The sets transposed over this chunk: each camera's ids are ascending, so its samples in
    // [b, e) are one range found by bisection; walking the cameras in ascending order lists each
    // sample's cameras ascending. `local` holds the chunk's cameras, indices into it the pair matrix.
    std::vector<std::uint32_t> local;
    std::vector<std::pair<std::uint64_t, std::uint64_t>> range;
    for (std::uint32_t c = 0; c < nc; ++c) {
      const std::uint32_t* ids0 = sets.ids.data() + sets.offsets[c];
      const std::uint32_t* ids1 = sets.ids.data() + sets.offsets[c + 1];
      const std::uint32_t* lo = std::lower_bound(ids0, ids1, static_cast<std::uint32_t>(b));
      const std::uint32_t* hi = std::lower_bound(lo, ids1, static_cast<std::uint32_t>(e));
      if (lo == hi) continue;
      local.push_back(c);
      range.emplace_back(static_cast<std::uint64_t>(lo - sets.ids.data()), static_cast<std::uint64_t>(hi - sets.ids.data()));
    }
    std::vector<std::uint32_t> first(e - b + 1, 0);
    for (const auto& [k0, k1] : range)
      for (std::uint64_t k = k0; k < k1; ++k) ++first[sets.ids[k] - b + 1];
    for (std::size_t s = 0; s < e - b; ++s) first[s + 1] += first[s];
    std::vector<std::uint32_t> cams(first.back());
    {
      std::vector<std::uint32_t> fill(first.begin(), first.end() - 1);
      for (std::uint32_t li = 0; li < local.size(); ++li)
        for (std::uint64_t k = range[li].first; k < range[li].second; ++k) cams[fill[sets.ids[k] - b]++] = li;
    }
    const std::size_t m = local.size();
    const bool dense = m <= kDenseCameras;
    std::vector<std::int64_t> matrix(dense ? m * m : 0, 0);
    std::unordered_map<std::uint64_t, std::int64_t> sparse;
    std::vector<View> views, scratch;
    ViewArrays va;
    PairRow row;
    for (std::size_t s = b; s < e; ++s) {
      const Vec3 p = sample_at(s);
      const Vec3 n = Vec3(t.nx_[s], t.ny_[s], t.nz_[s]).normalized();
      views.clear();
      for (std::uint32_t v = first[s - b]; v < first[s - b + 1]; ++v) {
        const std::uint32_t c = local[cams[v]];
        View w;
        double range_m = 0;
        if (!within(cameras_[c].position, p, dmax, range_m) || !(range_m > 0.0)) continue;
        w.d = (cameras_[c].position - p) / range_m;
        w.range_term = 1.0 - range_m / dmax;
        w.cos_theta = std::max(0.0, w.d.dot(n));
        w.gsd_cm = visibility_.frustum ? visibility_.frustum->gsd_cm(axes_[c], p, n) : visibility_.optics.gsd_cm(range_m);
        w.camera = c;
        w.local = cams[v];
        w.bin = 0;
        views.push_back(w);
      }
      out.views[s] = static_cast<std::uint32_t>(views.size());
      tot.views[std::min<std::size_t>(views.size(), 5)] += fixed_area(t.area_m2[s]);
      if (views.size() > options_.max_views) {
        ++tot.over_bound;
        Vec3 t1, t2;
        tangent_frame(n, t1, t2);
        for (View& w : views) w.bin = direction_bin(w.d, n, t1, t2);
        bound_views(views, options_.max_views, scratch);
      }
      va.assign(views);
      const std::size_t k = views.size();
      double q = 0.0, c_min = 1.0, tri2 = INFINITY;  // tri_error², as max(GSD)² / sin² α
      const std::int64_t area = fixed_area(t.area_m2[s]);
      for (std::size_t i = 0; i + 1 < k; ++i) {
        const std::size_t len = k - i - 1;
        row.resize(len);
        pair_row(va, i, lim, angle_term_.data(), row);
        // The sum in the pairs' order (i, then j ascending), as a plain loop over them would add it.
        for (std::size_t j = 0; j < len; ++j) q += row.w[j];
        c_min = std::min(c_min, row.c_min);
        tri2 = std::min(tri2, row.tri2);
        const std::uint32_t li = va.local[i];
        for (std::size_t j = 0; j < len; ++j) {
          if (row.link[j] == 0) continue;
          if (dense) matrix[static_cast<std::size_t>(li) * m + va.local[i + 1 + j]] += area;
          else sparse[static_cast<std::uint64_t>(va.camera[i]) << 32 | va.camera[i + 1 + j]] += area;
        }
      }
      out.recon[s] = static_cast<float>(q);
      out.parallax_deg[s] = k >= 2 ? static_cast<float>(std::acos(c_min) * 180.0 / M_PI) : 0.0f;
      if (std::isfinite(tri2)) out.tri_error_cm[s] = static_cast<float>(std::sqrt(tri2));
    }
    if (dense) {
      for (std::size_t i = 0; i < m; ++i)
        for (std::size_t j = i + 1; j < m; ++j)
          if (const std::int64_t a = matrix[i * m + j]; a != 0)
            tot.pairs.emplace_back(static_cast<std::uint64_t>(local[i]) << 32 | local[j], a);
    } else {
      tot.pairs.assign(sparse.begin(), sparse.end());
      std::sort(tot.pairs.begin(), tot.pairs.end());
    }
  });
  // The chunks' pair areas merged with the earlier bands' (integers: any order gives the same sums).
  std::vector<std::pair<std::uint64_t, std::int64_t>> all = std::move(pair_area_fixed_);
  for (auto& tot : totals) {
    all.insert(all.end(), tot.pairs.begin(), tot.pairs.end());
    for (int v = 0; v < 6; ++v) views_fixed_[v] += tot.views[v];
    over_bound_ += tot.over_bound;
  }
  std::sort(all.begin(), all.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  pair_area_fixed_.clear();
  for (const auto& [key, a] : all) {
    if (!pair_area_fixed_.empty() && pair_area_fixed_.back().first == key) pair_area_fixed_.back().second += a;
    else pair_area_fixed_.emplace_back(key, a);
  }
  recon_area_.reserve(recon_area_.size() + ns);
  for (std::size_t s = 0; s < ns; ++s) {
    recon_area_.push_back(area_key(out.recon[s], t.area_m2[s]));
    if (out.views[s] >= 2) parallax_area_.push_back(area_key(out.parallax_deg[s], t.area_m2[s]));
  }
  return out;
}

namespace {

// The area-weighted quantile of (value, area) keys: the least value whose cumulative area (in
// ascending order) reaches `share` of the total. Sorts `v` (a total order: the same sequence
// whatever order the keys came in). 0 when empty.
double area_quantile(std::vector<std::uint64_t>& v, double share) {
  if (v.empty()) return 0.0;
  sort_keys(v);
  double total = 0.0;
  for (const std::uint64_t key : v) total += key_area(key);
  double cum = 0.0;
  for (const std::uint64_t key : v) {
    cum += key_area(key);
    if (cum >= share * total) return key_value(key);
  }
  return key_value(v.back());
}

}  // namespace

Reconstruction ReconstructionAccumulator::finish() {
  Reconstruction r;
  r.options = options_;
  ExactSum total, weighted, at_target;
  for (const std::uint64_t key : recon_area_) {
    const float q = key_value(key), a = key_area(key);
    total += a;
    weighted += static_cast<double>(q) * a;
    if (q >= options_.target) at_target += a;
  }
  r.target_area_m2 = total.value();
  if (r.target_area_m2 > 0) {
    r.mean = weighted.value() / r.target_area_m2;
    r.share_at_target = at_target.value() / r.target_area_m2;
    for (int v = 0; v < 6; ++v) r.views_histogram[v] = area_of(views_fixed_[v]) / r.target_area_m2;
  }
  r.p05 = area_quantile(recon_area_, 0.05);
  r.parallax_p50_deg = area_quantile(parallax_area_, 0.5);
  std::vector<std::pair<std::uint32_t, std::uint32_t>> edges;
  for (const auto& [key, a] : pair_area_fixed_) {
    const auto i = static_cast<std::uint32_t>(key >> 32), j = static_cast<std::uint32_t>(key & 0xffffffffu);
    const double need = std::max(options_.link_min_area_m2,
                                 options_.link_min_overlap * area_of(std::min(camera_area_fixed_[i], camera_area_fixed_[j])));
    if (area_of(a) >= need && a > 0) edges.emplace_back(i, j);
  }
  r.links = edges.size();
  r.graph = view_graph_blocks(cameras_.size(), edges);
  r.samples_over_bound = over_bound_;
  for (const std::int64_t a : camera_area_fixed_) r.blind_cameras += a == 0 ? 1 : 0;
  recon_area_.clear(), parallax_area_.clear(), pair_area_fixed_.clear();
  return r;
}

Reconstruction reconstruct_tiled(const scene::Scene& scene, const SamplingOptions& sampling, int rows_per_tile,
                                 const std::vector<camera::Pose>& cameras, const VisibilityOptions& visibility,
                                 const ReconstructionOptions& options, const BandHook& band_hook) {
  SamplingOptions s = sampling;
  s.max_samples = std::numeric_limits<std::size_t>::max();
  const RasterPlan plan = plan_raster(scene, s);
  visibility.budget.check_memory(plan.nx * plan.ny * 16.0,
                                 fmt::format("the reconstructability values of the {:.0f} x {:.0f} raster", plan.nx, plan.ny));
  const int rows = std::max(1, rows_per_tile);
  ReconstructionAccumulator acc(cameras, visibility, options);
  for (int row0 = 0; row0 < plan.frame.ny; row0 += rows) {
    visibility.budget.check("the reconstructability of a tiled audit");
    const Target band = build_raster_band(scene, plan, row0, rows);
    if (band.size() == 0) continue;
    const VisibleSets sets = VisibilityKernel(scene, band, visibility).visible_sets(cameras);
    acc.add(band, sets);
    if (band_hook) band_hook(band, sets);
  }
  return acc.finish();
}

}  // namespace vantage::coverage
