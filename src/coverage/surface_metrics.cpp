#include "vantage/coverage/surface_metrics.hpp"

#include <algorithm>
#include <cmath>

#include "vantage/core/error.hpp"
#include "vantage/core/parallel.hpp"
#include "vantage/core/quantile.hpp"

namespace vantage::coverage {

namespace {
// Directions compared per sample: the pairwise test is quadratic, and 64 views of one point
// already decide whether two of them are 20° apart.
constexpr std::size_t kMaxViews = 64;

// The median and p95 as the audit's own (core/quantile.hpp); 0 for no values.
double median_of(std::vector<double> v) { return v.empty() ? 0.0 : select_in_place(v, median_index(v.size())); }
double p95_of(std::vector<double> v) { return v.empty() ? 0.0 : select_in_place(v, nearest_rank_index(v.size(), 0.95)); }
}  // namespace

SurfaceMetrics compute_surface_metrics(const Target& t, const CoverageResult& r, const VisibleSets& sets,
                                       const std::vector<camera::Pose>& cameras, double min_separation_deg) {
  if (!t.is_surface()) throw Error(ErrorCategory::kInternal, "compute_surface_metrics needs a surface target");
  const std::size_t n = t.size();
  // Transpose the visible sets: the cameras seeing each sample.
  std::vector<std::uint64_t> off(n + 1, 0);
  for (std::uint32_t s : sets.ids) ++off[s + 1];
  for (std::size_t s = 0; s < n; ++s) off[s + 1] += off[s];
  std::vector<std::uint32_t> cams(off[n]);
  {
    std::vector<std::uint64_t> fill(off.begin(), off.end() - 1);
    for (std::size_t c = 0; c + 1 < sets.offsets.size(); ++c)
      for (std::uint64_t k = sets.offsets[c]; k < sets.offsets[c + 1]; ++k)
        cams[fill[sets.ids[k]]++] = static_cast<std::uint32_t>(c);
  }
  const double cos_sep = std::cos(min_separation_deg * M_PI / 180.0);
  std::vector<float> best_inc(n, NAN);
  std::vector<char> multi(n, 0);
  parallel_for(n, 4096, [&](std::size_t s0, std::size_t s1) {
    std::vector<Vec3> dirs;
    for (std::size_t s = s0; s < s1; ++s) {
      if (off[s + 1] == off[s]) continue;
      const Vec3 p(t.x[s], t.y[s], t.z[s]), nrm(t.nx_[s], t.ny_[s], t.nz_[s]);
      dirs.clear();
      double best = 1e9;
      for (std::uint64_t k = off[s]; k < off[s + 1]; ++k) {
        const Vec3 d = (cameras[cams[k]].position - p).normalized();
        best = std::min(best, std::acos(std::clamp(nrm.dot(d), -1.0, 1.0)) * 180.0 / M_PI);
        if (dirs.size() < kMaxViews) dirs.push_back(d);
      }
      best_inc[s] = static_cast<float>(best);
      bool found = false;
      for (std::size_t i = 0; i < dirs.size() && !found; ++i)
        for (std::size_t j = i + 1; j < dirs.size() && !found; ++j) found = dirs[i].dot(dirs[j]) <= cos_sep;
      multi[s] = found ? 1 : 0;
    }
  });

  SurfaceMetrics m;
  m.min_separation_deg = min_separation_deg;
  std::array<std::vector<double>, 3> gsd, inc;
  for (int c = 0; c < 3; ++c) m.classes[c].surface_class = static_cast<SurfaceClass>(c);
  m.face_seen_count.assign(t.faces, 0);
  m.face_coverage.assign(t.faces, 0.0f);
  std::vector<double> face_area(t.faces, 0.0), face_seen(t.faces, 0.0);
  for (std::size_t s = 0; s < n; ++s) {
    ClassMetrics& cm = m.classes[static_cast<int>(t.surface_class[s])];
    const double a = t.area_m2[s];
    const std::uint32_t k = r.count[s];
    ++cm.samples;
    cm.area_m2 += a;
    if (cm.multiplicity_histogram_m2.size() <= k) cm.multiplicity_histogram_m2.resize(k + 1, 0.0);
    cm.multiplicity_histogram_m2[k] += a;
    const std::uint32_t f = t.face[s];
    face_area[f] += a;
    m.face_seen_count[f] = std::max(m.face_seen_count[f], k);
    if (k == 0) continue;
    cm.covered_area_m2 += a;
    face_seen[f] += a;
    if (multi[s]) cm.multi_view_area_m2 += a;
    if (std::isfinite(r.best_gsd_cm[s])) gsd[static_cast<int>(t.surface_class[s])].push_back(r.best_gsd_cm[s]);
    if (!std::isnan(best_inc[s])) inc[static_cast<int>(t.surface_class[s])].push_back(best_inc[s]);
  }
  for (int c = 0; c < 3; ++c) {
    ClassMetrics& cm = m.classes[c];
    if (cm.area_m2 > 0) {
      cm.coverage = cm.covered_area_m2 / cm.area_m2;
      cm.multi_view_share = cm.multi_view_area_m2 / cm.area_m2;
    }
    cm.gsd_median_cm = median_of(gsd[c]);
    cm.gsd_p95_cm = p95_of(gsd[c]);
    cm.incidence_median_deg = median_of(inc[c]);
    double sum = 0;
    for (double v : inc[c]) sum += v;
    cm.incidence_mean_deg = inc[c].empty() ? 0.0 : sum / static_cast<double>(inc[c].size());
  }
  for (std::size_t f = 0; f < t.faces; ++f)
    if (face_area[f] > 0) m.face_coverage[f] = static_cast<float>(face_seen[f] / face_area[f]);
  // A triangle's samples are contiguous and of equal area: its median is the middle count.
  m.face_median_count.assign(t.faces, 0);
  std::vector<std::uint32_t> c;
  for (std::size_t s0 = 0; s0 < n;) {
    std::size_t s1 = s0;
    while (s1 < n && t.face[s1] == t.face[s0]) ++s1;
    c.assign(r.count.begin() + static_cast<std::ptrdiff_t>(s0), r.count.begin() + static_cast<std::ptrdiff_t>(s1));
    std::nth_element(c.begin(), c.begin() + static_cast<std::ptrdiff_t>(c.size() / 2), c.end());
    m.face_median_count[t.face[s0]] = c[c.size() / 2];
    s0 = s1;
  }
  return m;
}

}  // namespace vantage::coverage
