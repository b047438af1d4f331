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
    : oz_(origin.z()) {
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
  // Inverse cell sizes on the float vertices (the exact cell test divides by them), and the
  // float-frame heights: the float of (z − origin.z), NaN for nodata, as Embree's vertices.
  inv_w_.resize(static_cast<std::size_t>(ncx_));
  inv_h_.resize(static_cast<std::size_t>(ncy_));
  for (int i = 0; i < ncx_; ++i) inv_w_[i] = 1.0 / (xs_[i + 1] - xs_[i]);
  for (int j = 0; j < ncy_; ++j) inv_h_[j] = 1.0 / (ys_[j + 1] - ys_[j]);
  zf_.resize(field.z.size());
  for (std::size_t k = 0; k < field.z.size(); ++k) {
    const float z = field.z[k];
    zf_[k] = std::isnan(z) ? z : static_cast<float>(static_cast<double>(z) - oz_);
  }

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
  std::vector<std::vector<float>> level;  // level[L − 1]: max over blocks of 2^L × 2^L cells
  level.push_back(std::move(l1));
  level_w_.push_back(w);
  while (w > 1 || h > 1) {
    const int w2 = (w + 1) / 2, h2 = (h + 1) / 2;
    const std::vector<float>& lo = level.back();
    std::vector<float> up(static_cast<std::size_t>(w2) * h2, kNoSurface);
    for (int j = 0; j < h; ++j)
      for (int i = 0; i < w; ++i) {
        float& slot = up[static_cast<std::size_t>(j / 2) * w2 + i / 2];
        slot = std::max(slot, lo[static_cast<std::size_t>(j) * w + i]);
      }
    level.push_back(std::move(up));
    level_w_.push_back(w2);
    w = w2, h = h2;
  }
  // Each level dilated by its 3 × 3 block neighbourhood: from any point of block b the segment
  // may run on for at least one block's width in any direction under that one bound.
  for (std::size_t l = 0; l < level.size(); ++l) {
    const int lw = level_w_[l], lh = static_cast<int>(level[l].size()) / lw;
    const std::vector<float>& lo = level[l];
    std::vector<float> rows(lo.size(), kNoSurface), dil(lo.size(), kNoSurface);
    for (int j = 0; j < lh; ++j)
      for (int i = 0; i < lw; ++i) {
        float m = lo[static_cast<std::size_t>(j) * lw + i];
        if (i > 0) m = std::max(m, lo[static_cast<std::size_t>(j) * lw + i - 1]);
        if (i + 1 < lw) m = std::max(m, lo[static_cast<std::size_t>(j) * lw + i + 1]);
        rows[static_cast<std::size_t>(j) * lw + i] = m;
      }
    for (int j = 0; j < lh; ++j)
      for (int i = 0; i < lw; ++i) {
        float m = rows[static_cast<std::size_t>(j) * lw + i];
        if (j > 0) m = std::max(m, rows[static_cast<std::size_t>(j - 1) * lw + i]);
        if (j + 1 < lh) m = std::max(m, rows[static_cast<std::size_t>(j + 1) * lw + i]);
        dil[static_cast<std::size_t>(j) * lw + i] = m;
      }
    dilated_.push_back(std::move(dil));
  }
}

// Embree's vertex z: the float of (z − origin.z); NaN for nodata.
[[gnu::always_inline]] inline double HeightFieldOccluder::vz(int i, int j) const {
  return static_cast<double>(zf_[static_cast<std::size_t>(j) * static_cast<std::size_t>(ncx_ + 1) + static_cast<std::size_t>(i)]);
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

// The least and greatest height of the segment over the surface of cell (i, j) for t ∈ [t, te]
// (the segment's z is oz + t·dz): over one cell the surface under the segment is linear on each
// side of the cell's diagonal, and so is the segment, so the difference is piecewise linear
// with a break only where the segment crosses the diagonal: its extremes are at the entry, the
// exit or that crossing. Exact for the two triangles, with no epsilon. False for a nodata cell.
[[gnu::always_inline]] inline bool HeightFieldOccluder::cell_gaps(int i, int j, const double (&z)[4], const Vec3& o, const Vec3& d,
                                                                  double oz, double dz, double t, double te, double& lo,
                                                                  double& hi) const {
  const double z00 = z[0], z10 = z[1], z11 = z[2], z01 = z[3];
  if (std::isnan(z00) || std::isnan(z10) || std::isnan(z11) || std::isnan(z01)) return false;
  const double x0 = xs_[i], y0 = ys_[j];
  const double isx = inv_w_[i], isy = inv_h_[j];
  // Height of the segment over the surface at parameter t (Scene's add_cell split).
  auto gap = [&](double tt) {
    const double s = (o.x() + tt * d.x() - x0) * isx, u = (o.y() + tt * d.y() - y0) * isy;
    const double zs = s + u <= 1.0 ? z00 + s * (z10 - z00) + u * (z01 - z00)
                                   : z11 + (1.0 - s) * (z01 - z11) + (1.0 - u) * (z10 - z11);
    return oz + tt * dz - zs;
  };
  const double ga = gap(t), gb = gap(te);
  lo = std::min(ga, gb), hi = std::max(ga, gb);
  const double da = (o.x() + t * d.x() - x0) * isx + (o.y() + t * d.y() - y0) * isy - 1.0;
  const double db = (o.x() + te * d.x() - x0) * isx + (o.y() + te * d.y() - y0) * isy - 1.0;
  if ((da < 0.0) != (db < 0.0)) {
    const double gc = gap(t + (te - t) * (da / (da - db)));
    lo = std::min(lo, gc), hi = std::max(hi, gc);
  }
  return true;
}

// Clips t ∈ [t0, t1] of the segment to the grid's rectangle (slabs; outside it there is no
// surface); false when nothing is left. Also gives the direction's signs and inverses.
bool HeightFieldOccluder::clip(const Vec3& o, const Vec3& d, double& t0, double& t1, Steps& st) const {
  st.sx = d.x() > 0 ? 1 : (d.x() < 0 ? -1 : 0), st.sy = d.y() > 0 ? 1 : (d.y() < 0 ? -1 : 0);
  st.inv_x = st.sx != 0 ? 1.0 / d.x() : 0.0, st.inv_y = st.sy != 0 ? 1.0 / d.y() : 0.0;
  auto slab = [&](double oc, int sc, double inv, double lo, double hi) {
    if (sc == 0) {
      if (oc < lo || oc > hi) t1 = -1.0, t0 = 1.0;  // parallel and outside: empty
      return;
    }
    double ta = (lo - oc) * inv, tb = (hi - oc) * inv;
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta), t1 = std::min(t1, tb);
  };
  slab(o.x(), st.sx, st.inv_x, xs_.front(), xs_.back());
  slab(o.y(), st.sy, st.inv_y, ys_.front(), ys_.back());
  return t0 <= t1;
}

// Every cell the segment crosses, in order (a 2D DDA), with its least height over each.
double HeightFieldOccluder::min_clearance(const Vec3& o, const Vec3& d, double t0, double t1) const {
  Steps st;
  if (!clip(o, d, t0, t1, st)) return kInfD;
  const int sx = st.sx, sy = st.sy;
  int i = locate_x(o.x() + t0 * d.x()), j = locate_y(o.y() + t0 * d.y());
  double t = t0, least = kInfD;
  for (;;) {
    const double tx = sx > 0 ? (xs_[i + 1] - o.x()) * st.inv_x : (sx < 0 ? (xs_[i] - o.x()) * st.inv_x : kInfD);
    const double ty = sy > 0 ? (ys_[j + 1] - o.y()) * st.inv_y : (sy < 0 ? (ys_[j] - o.y()) * st.inv_y : kInfD);
    const double te = std::max(t, std::min(std::min(tx, ty), t1));
    double lo, hi;
    if (cell_gaps(i, j, {vz(i, j), vz(i + 1, j), vz(i + 1, j + 1), vz(i, j + 1)}, o, d, o.z(), d.z(), t, te, lo, hi))
      least = std::min(least, lo);
    if (te >= t1) break;
    if (tx <= ty) {
      i += sx;
      if (i < 0 || i >= ncx_) break;
    } else {
      j += sy;
      if (j < 0 || j >= ncy_) break;
    }
    t = te;
  }
  return least;
}

// Occlusion: does the segment meet the surface raised by `margin_m`? The walk skips by the
// dilated levels: if the segment stays above the bound of the 3 × 3 neighbourhood of the level-L
// block holding its current point until it leaves that neighbourhood, nothing there can touch
// it, and it has moved on by at least one cell (one block of level L, less the part of its own
// cell behind it). The next try is one level coarser (a rising ray clears ever more), a failed
// try one finer; where even level 1 fails, the current cell is tested exactly and the walk steps
// into the next cell. Cells are located on the float vertex table, so that a point within float
// rounding of a cell line may be placed in the cell behind: the neighbourhood still holds the
// whole step, and the step still ends at least one cell ahead.
bool HeightFieldOccluder::occluded(const Vec3& o, const Vec3& d, double t0, double t1, double margin_m) const {
  Steps st;
  if (!clip(o, d, t0, t1, st)) return false;
  const int sx = st.sx, sy = st.sy;
  const double inv_x = st.inv_x, inv_y = st.inv_y;
  const double oz = o.z() - margin_m, dz = d.z();
  auto seg_z = [&](double t) { return oz + t * dz; };
  const double z_end = seg_z(t1);
  if (std::min(seg_z(t0), z_end) > zmax_) return false;

  const int top = static_cast<int>(dilated_.size());
  int i = locate_x(o.x() + t0 * d.x()), j = locate_y(o.y() + t0 * d.y());
  int level = 1;
  double t = t0;
  for (;;) {
    // Skips from the current point, coarsest first that holds.
    bool skipped = false;
    while (level >= 1) {
      const int bi = i >> level, bj = j >> level;
      const float m = dilated_[level - 1][static_cast<std::size_t>(bj) * level_w_[level - 1] + bi];
      const double zt = seg_z(t);
      if (!(zt > m)) {
        --level;
        continue;
      }
      const int vx = sx > 0 ? std::min((bi + 2) << level, ncx_) : std::max((bi - 1) << level, 0);
      const int vy = sy > 0 ? std::min((bj + 2) << level, ncy_) : std::max((bj - 1) << level, 0);
      const double tx = sx != 0 ? (xs_[vx] - o.x()) * inv_x : kInfD;
      const double ty = sy != 0 ? (ys_[vy] - o.y()) * inv_y : kInfD;
      const double te = std::min(std::min(tx, ty), t1);
      if (!(seg_z(te) > m)) {
        --level;
        continue;
      }
      if (te >= t1) return false;
      t = te;
      i = locate_x(o.x() + t * d.x()), j = locate_y(o.y() + t * d.y());
      if (std::min(seg_z(t), z_end) > zmax_) return false;  // above everything from here on
      if (level < top) ++level;
      skipped = true;
      break;
    }
    if (skipped) continue;
    // Level 0: cell (i, j) exactly, from t to where the segment leaves it.
    const double tx = sx > 0 ? (xs_[i + 1] - o.x()) * inv_x : (sx < 0 ? (xs_[i] - o.x()) * inv_x : kInfD);
    const double ty = sy > 0 ? (ys_[j + 1] - o.y()) * inv_y : (sy < 0 ? (ys_[j] - o.y()) * inv_y : kInfD);
    const double te = std::max(t, std::min(std::min(tx, ty), t1));
    const double z00 = vz(i, j), z10 = vz(i + 1, j), z11 = vz(i + 1, j + 1), z01 = vz(i, j + 1);
    // Wholly above or wholly under the cell's four corners: no crossing here (and no division).
    const double zs_t = seg_z(t), zs_e = seg_z(te);
    const double seg_lo = std::min(zs_t, zs_e), seg_hi = std::max(zs_t, zs_e);
    const bool apart = seg_lo > std::max(std::max(z00, z10), std::max(z11, z01)) ||
                       seg_hi < std::min(std::min(z00, z10), std::min(z11, z01));
    double lo, hi;
    // A zero of the continuous piecewise-linear gap: the segment crosses or touches a triangle.
    // A segment wholly under the surface crosses nothing, as for Embree.
    if (!apart && cell_gaps(i, j, {z00, z10, z11, z01}, o, d, oz, dz, t, te, lo, hi) && lo <= 0.0 && hi >= 0.0) return true;
    if (te >= t1) return false;
    // Into the neighbour across the side the segment leaves by; the other index stays (a
    // relocation there could undo the step at a corner).
    if (tx <= ty) {
      i += sx;
      if (i < 0 || i >= ncx_) return false;
    } else {
      j += sy;
      if (j < 0 || j >= ncy_) return false;
    }
    t = te;
    if (std::min(seg_z(t), z_end) > zmax_) return false;
    level = 1;
  }
}

void HeightFieldOccluder::occluded16(const PacketMask16& mask, RayPacket16& p) const {
  // Ray by ray: a test of the whole bundle's upper part against the pyramid (one box per piece
  // of the 16 rays) cost more than it saved once each walk skips by the dilated levels
  // (measured with bench --dem: 0.058 vs 0.061 ms per camera).
  for (int k = 0; k < 16; ++k) {
    if (mask.valid[k] == 0) continue;
    if (occluded(Vec3(p.org_x[k], p.org_y[k], p.org_z[k]), Vec3(p.dir_x[k], p.dir_y[k], p.dir_z[k]), p.tnear[k], p.tfar[k], 0.0))
      p.tfar[k] = -std::numeric_limits<float>::infinity();
  }
}

std::size_t HeightFieldOccluder::memory_bytes() const {
  std::size_t n = (xs_.size() + ys_.size() + inv_w_.size() + inv_h_.size()) * sizeof(double) + zf_.size() * sizeof(float);
  for (const auto& l : dilated_) n += l.size() * sizeof(float);
  return n;
}

}  // namespace vantage::scene
