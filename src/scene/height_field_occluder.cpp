#include "vantage/scene/height_field_occluder.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "vantage/core/error.hpp"

namespace vantage::scene {

namespace {
constexpr double kInfD = std::numeric_limits<double>::infinity();
constexpr float kNoSurface = -std::numeric_limits<float>::infinity();
}  // namespace

HeightFieldOccluder::HeightFieldOccluder(const geometry::HeightField& field, const Vec3& origin)
    : field_(&field), oz_(origin.z()) {
  if (field.nx < 2 || field.ny < 2) throw Error(ErrorCategory::kInput, "DEM needs at least 2 x 2 samples");
  ncx_ = field.nx - 1;
  ncy_ = field.ny - 1;
  inv_dx_ = 1.0 / field.dx;
  inv_dy_ = 1.0 / field.dy;
  // The same expressions as Scene::Impl::attach_grid, so that the vertices are Embree's floats.
  xs_.resize(static_cast<std::size_t>(field.nx));
  ys_.resize(static_cast<std::size_t>(field.ny));
  for (int i = 0; i < field.nx; ++i) xs_[i] = static_cast<float>(field.x0 + i * field.dx - origin.x());
  for (int j = 0; j < field.ny; ++j) ys_[j] = static_cast<float>(field.y0 + j * field.dy - origin.y());

  // Level 1 straight from the vertices: block (bi, bj) holds cells 2bi..2bi+1 × 2bj..2bj+1. A
  // cell counts only when its four corners are valid (nodata cells are holes, as in the scene).
  zmax_ = -kInfD;
  int w = (ncx_ + 1) / 2, h = (ncy_ + 1) / 2;
  std::vector<float> l1(static_cast<std::size_t>(w) * h, kNoSurface);
  for (int j = 0; j < ncy_; ++j)
    for (int i = 0; i < ncx_; ++i) {
      const double a = vz(i, j), b = vz(i + 1, j), c = vz(i + 1, j + 1), d = vz(i, j + 1);
      if (std::isnan(a) || std::isnan(b) || std::isnan(c) || std::isnan(d)) continue;
      const float m = static_cast<float>(std::max(std::max(a, b), std::max(c, d)));
      float& slot = l1[static_cast<std::size_t>(j / 2) * w + i / 2];
      slot = std::max(slot, m);
      zmax_ = std::max(zmax_, static_cast<double>(m));
    }
  level_.push_back(std::move(l1));
  level_w_.push_back(w);
  while (w > 1 || h > 1) {
    const int w2 = (w + 1) / 2, h2 = (h + 1) / 2;
    const std::vector<float>& lo = level_.back();
    std::vector<float> up(static_cast<std::size_t>(w2) * h2, kNoSurface);
    for (int j = 0; j < h; ++j)
      for (int i = 0; i < w; ++i) {
        float& slot = up[static_cast<std::size_t>(j / 2) * w2 + i / 2];
        slot = std::max(slot, lo[static_cast<std::size_t>(j) * w + i]);
      }
    level_.push_back(std::move(up));
    level_w_.push_back(w2);
    w = w2, h = h2;
  }
}

// Embree's vertex z: the float of (z − origin.z); NaN for nodata.
[[gnu::always_inline]] inline double HeightFieldOccluder::vz(int i, int j) const {
  const float z = field_->z[static_cast<std::size_t>(j) * field_->nx + i];
  return std::isnan(z) ? static_cast<double>(z) : static_cast<double>(static_cast<float>(static_cast<double>(z) - oz_));
}

// The cell column holding x: the spacing guesses, the float vertex table decides.
[[gnu::always_inline]] inline int HeightFieldOccluder::locate_x(double x) const {
  int i = std::clamp(static_cast<int>(std::floor((x - xs_[0]) * inv_dx_)), 0, ncx_ - 1);
  while (i > 0 && x < xs_[i]) --i;
  while (i < ncx_ - 1 && x >= xs_[i + 1]) ++i;
  return i;
}

[[gnu::always_inline]] inline int HeightFieldOccluder::locate_y(double y) const {
  int j = std::clamp(static_cast<int>(std::floor((y - ys_[0]) * inv_dy_)), 0, ncy_ - 1);
  while (j > 0 && y < ys_[j]) --j;
  while (j < ncy_ - 1 && y >= ys_[j + 1]) ++j;
  return j;
}

// The DDA. Over one cell the surface under the segment is linear on each side of the cell's
// diagonal, and so is the segment: their height difference is piecewise linear in t with a
// break only where the segment crosses the diagonal, so its least value over the cell is at
// the entry, the exit or that crossing. That is exact for the two triangles, with no epsilon.
// kMin = false: does the difference reach `margin_m` (pyramid skips, early exit)?
// kMin = true: the least difference over the whole segment (every cell, no pyramid).
template <bool kMin>
double HeightFieldOccluder::walk(const Vec3& o, const Vec3& d, double t0, double t1, double margin_m) const {
  // Clip to the grid's rectangle (slabs); outside it there is no surface.
  const double xlo = xs_.front(), xhi = xs_.back(), ylo = ys_.front(), yhi = ys_.back();
  const int sx = d.x() > 0 ? 1 : (d.x() < 0 ? -1 : 0), sy = d.y() > 0 ? 1 : (d.y() < 0 ? -1 : 0);
  const double inv_x = sx != 0 ? 1.0 / d.x() : 0.0, inv_y = sy != 0 ? 1.0 / d.y() : 0.0;
  auto slab = [&](double oc, int sc, double inv, double lo, double hi) {
    if (sc == 0) {
      if (oc < lo || oc > hi) t1 = -1.0, t0 = 1.0;  // parallel and outside: empty
      return;
    }
    double ta = (lo - oc) * inv, tb = (hi - oc) * inv;
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta), t1 = std::min(t1, tb);
  };
  slab(o.x(), sx, inv_x, xlo, xhi);
  slab(o.y(), sy, inv_y, ylo, yhi);
  const double none = kMin ? kInfD : 0.0;
  if (!(t0 <= t1)) return none;
  const double oz = o.z() - margin_m, dz = d.z();
  auto seg_z = [&](double t) { return oz + t * dz; };
  if (!kMin && std::min(seg_z(t0), seg_z(t1)) > zmax_) return 0.0;

  int i = locate_x(o.x() + t0 * d.x()), j = locate_y(o.y() + t0 * d.y());
  const int lmax = kMin ? 0 : static_cast<int>(level_.size());
  int level = 0;
  double t = t0, least = kInfD;
  for (;;) {
    // The level-L block holding cell (i, j): its cells and where the segment leaves it.
    const int bi = i >> level, bj = j >> level;
    const int ci0 = bi << level, ci1 = std::min((bi + 1) << level, ncx_) - 1;
    const int cj0 = bj << level, cj1 = std::min((bj + 1) << level, ncy_) - 1;
    const double tx = sx > 0 ? (xs_[ci1 + 1] - o.x()) * inv_x : (sx < 0 ? (xs_[ci0] - o.x()) * inv_x : kInfD);
    const double ty = sy > 0 ? (ys_[cj1 + 1] - o.y()) * inv_y : (sy < 0 ? (ys_[cj0] - o.y()) * inv_y : kInfD);
    const double te = std::max(t, std::min(std::min(tx, ty), t1));
    if (level > 0) {
      const float m = level_[level - 1][static_cast<std::size_t>(bj) * level_w_[level - 1] + bi];
      if (!(std::min(seg_z(t), seg_z(te)) > m)) {  // may touch something in the block: look closer
        --level;
        continue;
      }
    } else {
      const double z00 = vz(i, j), z10 = vz(i + 1, j), z11 = vz(i + 1, j + 1), z01 = vz(i, j + 1);
      // Wholly above or wholly under the cell's four corners: no crossing here (and no division).
      const double zs_t = seg_z(t), zs_e = seg_z(te);
      const double seg_lo = std::min(zs_t, zs_e), seg_hi = std::max(zs_t, zs_e);
      const bool apart = !kMin && (seg_lo > std::max(std::max(z00, z10), std::max(z11, z01)) ||
                                   seg_hi < std::min(std::min(z00, z10), std::min(z11, z01)));
      if (!apart && !(std::isnan(z00) || std::isnan(z10) || std::isnan(z11) || std::isnan(z01))) {
        const double x0 = xs_[i], y0 = ys_[j];
        const double isx = 1.0 / (xs_[i + 1] - x0), isy = 1.0 / (ys_[j + 1] - y0);
        // Height of the segment over the surface at parameter t (Scene's add_cell split).
        auto gap = [&](double tt) {
          const double s = (o.x() + tt * d.x() - x0) * isx, u = (o.y() + tt * d.y() - y0) * isy;
          const double zs = s + u <= 1.0 ? z00 + s * (z10 - z00) + u * (z01 - z00)
                                         : z11 + (1.0 - s) * (z01 - z11) + (1.0 - u) * (z10 - z11);
          return seg_z(tt) - zs;
        };
        const double ga = gap(t), gb = gap(te);
        double lo = std::min(ga, gb), hi = std::max(ga, gb);
        const double da = (o.x() + t * d.x() - x0) * isx + (o.y() + t * d.y() - y0) * isy - 1.0;
        const double db = (o.x() + te * d.x() - x0) * isx + (o.y() + te * d.y() - y0) * isy - 1.0;
        if ((da < 0.0) != (db < 0.0)) {
          const double gc = gap(t + (te - t) * (da / (da - db)));
          lo = std::min(lo, gc), hi = std::max(hi, gc);
        }
        if constexpr (kMin) {
          least = std::min(least, lo);
        } else {
          // The continuous piecewise-linear gap has a zero in the cell exactly when its
          // breakpoint values straddle 0: the segment crosses (or touches) a triangle. A segment
          // wholly under the surface crosses nothing, as for Embree.
          if (lo <= 0.0 && hi >= 0.0) return 1.0;
        }
      }
    }
    // Past the block: into the neighbour across the side the segment leaves by.
    if (te >= t1) break;
    if (tx <= ty) {
      i = sx > 0 ? ci1 + 1 : ci0 - 1;
      if (i < 0 || i >= ncx_) break;
      j = std::clamp(locate_y(o.y() + te * d.y()), cj0, cj1);
    } else {
      j = sy > 0 ? cj1 + 1 : cj0 - 1;
      if (j < 0 || j >= ncy_) break;
      i = std::clamp(locate_x(o.x() + te * d.x()), ci0, ci1);
    }
    t = te;
    if (!kMin && seg_z(std::min(t, t1)) > zmax_ && seg_z(t1) > zmax_) break;  // above everything from here on
    if (level < lmax) ++level;  // optimistic: try the coarser block next
  }
  return kMin ? least + margin_m : 0.0;
}

bool HeightFieldOccluder::occluded(const Vec3& org, const Vec3& dir, double t0, double t1, double margin_m) const {
  return walk<false>(org, dir, t0, t1, margin_m) != 0.0;
}

double HeightFieldOccluder::min_clearance(const Vec3& org, const Vec3& dir, double t0, double t1) const {
  return walk<true>(org, dir, t0, t1, 0.0);
}

namespace {
// Packet pieces: the bundle's parameter range is halved from the top, [1/2, 1], [1/4, 1/2], …,
// down to [0, 2^-kPieceLevels]; the rest of each ray is walked one by one.
constexpr int kPieceLevels = 5;
}  // namespace

void HeightFieldOccluder::occluded16(const PacketMask16& mask, RayPacket16& p) const {
  // The 16 rays of a packet leave neighbouring samples for one camera: their upper parts run
  // side by side high over the terrain. One test per piece of the bundle (its XY box against the
  // pyramid's block maxima under that box, its lowest end against them) clears that piece for all
  // 16 rays at once; each ray then walks only the part below the lowest cleared piece.
  // An upper bound of the surface over the XY box: the maxima of the (at most 2 × 2) blocks of
  // the finest level whose blocks cover the box's cells, with one cell of slack on each side
  // (cells are found from the spacing, not the float vertex table).
  auto box_max = [&](double xl, double xh, double yl, double yh) -> double {
    const int i0 = std::clamp(static_cast<int>(std::floor((xl - xs_[0]) * inv_dx_)) - 1, 0, ncx_ - 1);
    const int i1 = std::clamp(static_cast<int>(std::floor((xh - xs_[0]) * inv_dx_)) + 1, 0, ncx_ - 1);
    const int j0 = std::clamp(static_cast<int>(std::floor((yl - ys_[0]) * inv_dy_)) - 1, 0, ncy_ - 1);
    const int j1 = std::clamp(static_cast<int>(std::floor((yh - ys_[0]) * inv_dy_)) + 1, 0, ncy_ - 1);
    const int top = static_cast<int>(level_.size());
    int l = 1;
    while (l < top && ((i1 >> l) - (i0 >> l) > 1 || (j1 >> l) - (j0 >> l) > 1)) ++l;
    const std::vector<float>& lv = level_[l - 1];
    const std::size_t w = static_cast<std::size_t>(level_w_[l - 1]);
    const std::size_t a = static_cast<std::size_t>(i0 >> l), b = static_cast<std::size_t>(i1 >> l);
    const std::size_t c = static_cast<std::size_t>(j0 >> l) * w, d = static_cast<std::size_t>(j1 >> l) * w;
    return std::max(std::max(lv[c + a], lv[c + b]), std::max(lv[d + a], lv[d + b]));
  };
  // Lane k at s ∈ [0, 1] is a + s·b (t = tnear + s·(tfar − tnear)); invalid lanes repeat a
  // valid one so that the box loops below have no branch and vectorise.
  int first = -1;
  for (int k = 0; k < 16 && first < 0; ++k)
    if (mask.valid[k] != 0) first = k;
  if (first < 0) return;
  alignas(64) float ax[16], ay[16], az[16], bx[16], by[16], bz[16];
  for (int k = 0; k < 16; ++k) {
    const int m = mask.valid[k] != 0 ? k : first;
    const float span = p.tfar[m] - p.tnear[m];
    ax[k] = p.org_x[m] + p.tnear[m] * p.dir_x[m], bx[k] = span * p.dir_x[m];
    ay[k] = p.org_y[m] + p.tnear[m] * p.dir_y[m], by[k] = span * p.dir_y[m];
    az[k] = p.org_z[m] + p.tnear[m] * p.dir_z[m], bz[k] = span * p.dir_z[m];
  }
  // Float rounding of these boxes (≈ 1e-7 of a few km) is covered by box_max's cell of slack in
  // XY and by 1 cm in z; the slack only makes the test more cautious.
  constexpr float kZSlackM = 0.01f;
  double s_end = 1.0;  // every lane is clear over s ∈ [s_end, 1]
  for (int piece = 0; piece < kPieceLevels; ++piece) {
    const float sa = static_cast<float>(s_end * 0.5), sb = static_cast<float>(s_end);
    float xl = INFINITY, xh = -INFINITY, yl = INFINITY, yh = -INFINITY, zl = INFINITY;
    for (int k = 0; k < 16; ++k) {
      const float x0 = ax[k] + sa * bx[k], x1 = ax[k] + sb * bx[k];
      const float y0 = ay[k] + sa * by[k], y1 = ay[k] + sb * by[k];
      const float z0 = az[k] + sa * bz[k], z1 = az[k] + sb * bz[k];
      xl = std::min(xl, std::min(x0, x1)), xh = std::max(xh, std::max(x0, x1));
      yl = std::min(yl, std::min(y0, y1)), yh = std::max(yh, std::max(y0, y1));
      zl = std::min(zl, std::min(z0, z1));
    }
    if (!(static_cast<double>(zl) - kZSlackM > box_max(xl, xh, yl, yh))) break;
    s_end = sa;
  }
  for (int k = 0; k < 16; ++k) {
    if (mask.valid[k] == 0) continue;
    const double t1 = p.tnear[k] + s_end * (static_cast<double>(p.tfar[k]) - p.tnear[k]);
    if (walk<false>(Vec3(p.org_x[k], p.org_y[k], p.org_z[k]), Vec3(p.dir_x[k], p.dir_y[k], p.dir_z[k]), p.tnear[k], t1,
                    0.0) != 0.0)
      p.tfar[k] = -std::numeric_limits<float>::infinity();
  }
}

std::size_t HeightFieldOccluder::memory_bytes() const {
  std::size_t n = (xs_.size() + ys_.size()) * sizeof(double);
  for (const auto& l : level_) n += l.size() * sizeof(float);
  return n;
}

}  // namespace vantage::scene
