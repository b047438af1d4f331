#include "incremental_gsd.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace vantage::optimize::detail {

namespace {
constexpr double kInfinity = std::numeric_limits<double>::infinity();
// Histogram bins for the percentile: relative width 1e-4 from 1e-3 cm up, 2^18 of them (to
// about 10^8 cm): the percentile is then known to 0.01 %.
constexpr double kBinWidth = 1e-4;
constexpr double kBinFloorCm = 1e-3;
constexpr int kBins = 1 << 18;
// The order of the best two: ties go to the lower camera index, so the state does not depend
// on the order of pushes.
bool ranks_before(std::int64_t qa, std::uint32_t ca, std::int64_t qb, std::uint32_t cb) {
  return qa < qb || (qa == qb && ca < cb);
}
}  // namespace

IncrementalGsd::IncrementalGsd(const coverage::VisibilityKernel& kernel, const IncrementalCoverage& cov, std::vector<Vec2> xy,
                               bool percentile)
    : kernel_(&kernel), cov_(&cov), xy_(std::move(xy)), percentile_(percentile) {
  const std::size_t n = kernel.target().size();
  q1_.assign(n, kNone), q2_.assign(n, kNone);
  o1_.assign(n, kNoCamera), o2_.assign(n, kNoCamera);
  mark_.assign(n, 0);
  quanta_per_m_ = kernel.options().optics.gsd_cm(1.0) * kQuantaPerCm;
  const auto& t = kernel.target();
  for (double zs : t.z) zmin_ = std::min(zmin_, zs);
  const auto& vo = kernel.options();
  range_cap_m_ = vo.max_range_m;
  if (std::isfinite(vo.max_gsd_cm)) range_cap_m_ = std::min(range_cap_m_, vo.optics.range_for_gsd_m(vo.max_gsd_cm));
  reach_margin_m_ = 2.0 * std::max(t.resolution_m, 0.01) + 0.1;
  if (percentile_) tree_.assign(kBins + 1, 0);
  sample_bucket_ = kernel.sample_buckets();
  const std::size_t nb = kernel.bucket_count();
  bucket_start_.assign(nb + 1, 0);
  for (std::uint32_t b : sample_bucket_) ++bucket_start_[b + 1];
  for (std::size_t b = 0; b < nb; ++b) bucket_start_[b + 1] += bucket_start_[b];
  bucket_samples_.resize(n);
  std::vector<std::uint32_t> fill(bucket_start_.begin(), bucket_start_.end() - 1);
  for (std::size_t s = 0; s < n; ++s) bucket_samples_[fill[sample_bucket_[s]]++] = static_cast<std::uint32_t>(s);
  // Until rebuild(): nobody sees anything, so no bucket may be skipped.
  bucket_q1_.assign(nb, kNone), bucket_q2_.assign(nb, kNone);
  bucket_owner_lo_.assign(nb, kNoCamera), bucket_owner_hi_.assign(nb, 0);
  bucket_flag_.assign(nb, 0);
}

void IncrementalGsd::refresh_bucket(std::uint32_t b) {
  std::int64_t m1 = 0, m2 = 0;
  std::uint32_t lo = kNoCamera, hi = 0;
  for (std::uint32_t k = bucket_start_[b]; k < bucket_start_[b + 1]; ++k) {
    const std::uint32_t s = bucket_samples_[k];
    m1 = std::max(m1, q1_[s]), m2 = std::max(m2, q2_[s]);
    if (o1_[s] != kNoCamera) lo = std::min(lo, o1_[s]), hi = std::max(hi, o1_[s]);
  }
  bucket_q1_[b] = m1, bucket_q2_[b] = m2;
  bucket_owner_lo_[b] = lo, bucket_owner_hi_[b] = hi;
}

// A sample camera c at height z sees lies within (z − z_s)·tan(α/2) of it (eq. 6), within the
// range cap; two cells of margin absorb the float cone test (as the optimizer's conflicts).
double IncrementalGsd::reach(double z) const {
  return std::min(kernel_->options().cone.footprint_radius(std::max(0.0, z - zmin_)), range_cap_m_) + reach_margin_m_;
}

std::int64_t IncrementalGsd::gsd_q(std::size_t camera, double z, std::uint32_t s) const {
  const auto& t = kernel_->target();
  const double dx = xy_[camera].x() - t.x[s], dy = xy_[camera].y() - t.y[s], dz = z - t.z[s];
  // Positive: rounding by truncation of x + 0.5 (llround is a libm call in the hot loop).
  return static_cast<std::int64_t>(std::sqrt(dx * dx + dy * dy + dz * dz) * quanta_per_m_ + 0.5);
}

int IncrementalGsd::bin(std::int64_t q) const {
  const double cm = static_cast<double>(q) / kQuantaPerCm;
  const double b = std::floor(std::log(std::max(cm, kBinFloorCm) / kBinFloorCm) / std::log1p(kBinWidth));
  return static_cast<int>(std::clamp(b, 0.0, static_cast<double>(kBins - 1)));
}

void IncrementalGsd::fenwick_add(int b, std::int64_t w) {
  for (int k = b + 1; k <= kBins; k += k & -k) tree_[static_cast<std::size_t>(k)] += w;
}

// The first bin whose cumulative weight reaches ⌈fraction · total⌉ (the sorted-list rule of the
// audit's p95 for equal areas), returned as its upper edge.
double IncrementalGsd::fenwick_quantile(std::int64_t total_units, double fraction) const {
  if (total_units <= 0) return 0.0;
  const auto goal = static_cast<std::int64_t>(std::ceil(fraction * static_cast<double>(total_units) - 1e-9));
  int pos = 0;
  std::int64_t acc = 0;
  for (int step = kBins; step > 0; step >>= 1) {
    const int nxt = pos + step;
    if (nxt <= kBins && acc + tree_[static_cast<std::size_t>(nxt)] < goal) {
      pos = nxt;
      acc += tree_[static_cast<std::size_t>(nxt)];
    }
  }
  // pos is the count of bins whose cumulative weight stays below the goal: bin `pos` reaches it.
  return kBinFloorCm * std::exp(std::log1p(kBinWidth) * (pos + 1));
}

double IncrementalGsd::p95_cm() const { return percentile_ ? fenwick_quantile(units_, 0.95) : 0.0; }

void IncrementalGsd::push(std::uint32_t s, std::uint32_t camera, std::int64_t q) {
  if (ranks_before(q, camera, q1_[s], o1_[s])) {
    q2_[s] = q1_[s], o2_[s] = o1_[s];
    q1_[s] = q, o1_[s] = camera;
  } else if (ranks_before(q, camera, q2_[s], o2_[s])) {
    q2_[s] = q, o2_[s] = camera;
  }
}

template <class F>
void IncrementalGsd::for_union(const std::vector<std::uint32_t>& a, const std::vector<std::uint32_t>& b, F&& f) {
  std::size_t x = 0, y = 0;
  while (x < a.size() || y < b.size()) {
    if (y == b.size() || (x < a.size() && a[x] < b[y])) {
      f(a[x++], false);
    } else if (x == a.size() || b[y] < a[x]) {
      f(b[y++], true);
    } else {
      f(a[x], true);
      ++x, ++y;
    }
  }
}

void IncrementalGsd::rebuild(const std::vector<double>& z) {
  std::fill(q1_.begin(), q1_.end(), kNone), std::fill(q2_.begin(), q2_.end(), kNone);
  std::fill(o1_.begin(), o1_.end(), kNoCamera), std::fill(o2_.begin(), o2_.end(), kNoCamera);
  for (std::size_t c = 0; c < xy_.size(); ++c)
    for (std::uint32_t s : cov_->visible(c)) push(s, static_cast<std::uint32_t>(c), gsd_q(c, z[c], s));
  for (std::size_t b = 0; b < bucket_q1_.size(); ++b) refresh_bucket(static_cast<std::uint32_t>(b));
  sum_ = 0, units_ = 0;
  if (percentile_) std::fill(tree_.begin(), tree_.end(), 0);
  for (std::size_t s = 0; s < q1_.size(); ++s) {
    if (q1_[s] == kNone) continue;
    const std::int64_t u = cov_->units(static_cast<std::uint32_t>(s));
    sum_ += static_cast<__int128>(u) * q1_[s];
    units_ += u;
    if (percentile_) fenwick_add(bin(q1_[s]), u);
  }
}

std::vector<std::uint32_t> IncrementalGsd::owned(std::size_t i, const std::vector<std::uint32_t>& old_ids) const {
  std::vector<std::uint32_t> out;
  for (std::uint32_t s : old_ids)
    if (o1_[s] == i) out.push_back(s);
  return out;
}

template <class F>
void IncrementalGsd::for_changes(std::size_t i, double z, const std::vector<std::uint32_t>& owned_ids,
                                 const std::vector<std::uint32_t>& ids, F&& f) const {
  const auto& t = kernel_->target();
  const double cx = xy_[i].x(), cy = xy_[i].y();
  for (std::uint32_t s : ids) {
    mark_[s] |= 2;
    const std::int64_t others = o1_[s] == i ? q2_[s] : q1_[s];
    std::int64_t now = others;
    // Only a range that can round below the others' best needs its square root.
    const double dx = cx - t.x[s], dy = cy - t.y[s], dz = z - t.z[s], d2 = dx * dx + dy * dy + dz * dz;
    const double reach = (static_cast<double>(others) + 0.5) / quanta_per_m_;
    if (others == kNone || d2 < reach * reach) now = std::min(others, gsd_q(i, z, s));
    if (now != q1_[s]) f(s, now);
  }
  // The old samples i does not see now: only those i was best for change (to the second best).
  for (std::uint32_t s : owned_ids)
    if (!(mark_[s] & 2) && q2_[s] != q1_[s]) f(s, q2_[s]);
  for (std::uint32_t s : ids) mark_[s] = 0;
}

double IncrementalGsd::mean_with(std::size_t i, double z, const std::vector<std::uint32_t>& owned_ids,
                                 const std::vector<std::uint32_t>& ids) const {
  __int128 sum = sum_;
  std::int64_t units = units_;
  for_changes(i, z, owned_ids, ids, [&](std::uint32_t s, std::int64_t now) {
    const std::int64_t u = cov_->units(s);
    if (q1_[s] != kNone) sum -= static_cast<__int128>(u) * q1_[s], units -= u;
    if (now != kNone) sum += static_cast<__int128>(u) * now, units += u;
  });
  return mean_of(sum, units);
}

double IncrementalGsd::p95_with(std::size_t i, double z, const std::vector<std::uint32_t>& owned_ids,
                                const std::vector<std::uint32_t>& ids) {
  std::int64_t units = units_;
  struct Change {
    int from, to;
    std::int64_t u;
  };
  std::vector<Change> changes;
  for_changes(i, z, owned_ids, ids, [&](std::uint32_t s, std::int64_t now) {
    const std::int64_t u = cov_->units(s);
    const int from = q1_[s] == kNone ? -1 : bin(q1_[s]), to = now == kNone ? -1 : bin(now);
    if (from >= 0) units -= u;
    if (to >= 0) units += u;
    if (from != to) changes.push_back({from, to, u});
  });
  for (const auto& c : changes) {
    if (c.from >= 0) fenwick_add(c.from, -c.u);
    if (c.to >= 0) fenwick_add(c.to, c.u);
  }
  const double p = fenwick_quantile(units, 0.95);
  for (const auto& c : changes) {
    if (c.from >= 0) fenwick_add(c.from, c.u);
    if (c.to >= 0) fenwick_add(c.to, -c.u);
  }
  return p;
}

void IncrementalGsd::move(std::size_t i, double z, const std::vector<std::uint32_t>& old_ids,
                          const std::vector<std::uint32_t>& ids, const std::vector<double>& z_all,
                          const std::vector<std::uint32_t>& neighbours) {
  const auto cam = static_cast<std::uint32_t>(i);
  std::vector<std::uint32_t> touched;
  std::vector<char> in_new;
  for_union(old_ids, ids, [&](std::uint32_t s, bool now) {
    touched.push_back(s);
    in_new.push_back(static_cast<char>(now));
  });
  std::vector<std::int64_t> before(touched.size());
  for (std::size_t k = 0; k < touched.size(); ++k) before[k] = q1_[touched[k]];
  // Where i held one of the best two: if i now sees the sample at least as well, its entry is
  // replaced in place (every third camera ranks behind i's old value, so behind the new one
  // too); otherwise the sample lost its second best and is rebuilt from the neighbours whose
  // footprint (at their current height) can reach it. Lowering moves rebuild only the rim.
  const auto& t = kernel_->target();
  std::vector<std::uint32_t> rebuild;
  double x0 = kInfinity, y0 = kInfinity, x1 = -kInfinity, y1 = -kInfinity;
  for (std::size_t k = 0; k < touched.size(); ++k) {
    const std::uint32_t s = touched[k];
    if (o1_[s] != cam && o2_[s] != cam) continue;
    const std::int64_t was = o1_[s] == cam ? q1_[s] : q2_[s];
    // Also in place: i held the best and still ranks before the second (every other camera
    // ranks behind that one), so the best two are i and the old second.
    if (in_new[k] && (gsd_q(i, z, s) <= was || (o1_[s] == cam && ranks_before(gsd_q(i, z, s), cam, q2_[s], o2_[s])))) {
      if (o1_[s] == cam) q1_[s] = q2_[s], o1_[s] = o2_[s];
      q2_[s] = kNone, o2_[s] = kNoCamera;  // i is pushed back below
      continue;
    }
    rebuild.push_back(s);
    q1_[s] = q2_[s] = kNone, o1_[s] = o2_[s] = kNoCamera;
    x0 = std::min(x0, t.x[s]), x1 = std::max(x1, t.x[s]);
    y0 = std::min(y0, t.y[s]), y1 = std::max(y1, t.y[s]);
  }
  if (!rebuild.empty())
    for (std::uint32_t j : neighbours) {
      if (j == cam) continue;
      const double r = reach(z_all[j]);
      const double dx = std::max({x0 - xy_[j].x(), 0.0, xy_[j].x() - x1});
      const double dy = std::max({y0 - xy_[j].y(), 0.0, xy_[j].y() - y1});
      if (dx * dx + dy * dy > r * r) continue;
      const auto& vj = cov_->visible(j);
      // Both lists ascend: a galloping search from the last position (rims are runs of
      // neighbouring ids) for the samples within j's reach only. Scanning j's whole set cost
      // 30× more: a rim's bounding box meets some 30 footprints on a lattice.
      auto from = vj.begin();
      for (std::uint32_t s : rebuild) {
        const double ex = t.x[s] - xy_[j].x(), ey = t.y[s] - xy_[j].y();
        if (ex * ex + ey * ey > r * r) continue;
        std::size_t step = 1;
        auto hi = from;
        while (hi != vj.end() && *hi < s) {
          from = hi + 1;
          hi = static_cast<std::size_t>(vj.end() - from) > step ? from + static_cast<std::ptrdiff_t>(step) : vj.end();
          step *= 2;
        }
        from = std::lower_bound(from, hi, s);
        if (from != vj.end() && *from == s) push(s, j, gsd_q(j, z_all[j], s));
      }
    }
  for (std::uint32_t s : ids) push(s, cam, gsd_q(i, z, s));
  // Only the touched samples changed their best two: refresh their buckets, once each.
  std::vector<std::uint32_t> buckets;
  for (std::uint32_t s : touched)
    if (!bucket_flag_[sample_bucket_[s]]) bucket_flag_[sample_bucket_[s]] = 1, buckets.push_back(sample_bucket_[s]);
  for (std::uint32_t b : buckets) refresh_bucket(b), bucket_flag_[b] = 0;
  for (std::size_t k = 0; k < touched.size(); ++k) {
    const std::uint32_t s = touched[k];
    const std::int64_t a = before[k], b = q1_[s];
    if (a == b) continue;
    const std::int64_t u = cov_->units(s);
    if (a != kNone) {
      sum_ -= static_cast<__int128>(u) * a, units_ -= u;
      if (percentile_) fenwick_add(bin(a), -u);
    }
    if (b != kNone) {
      sum_ += static_cast<__int128>(u) * b, units_ += u;
      if (percentile_) fenwick_add(bin(b), u);
    }
  }
}

}  // namespace vantage::optimize::detail
