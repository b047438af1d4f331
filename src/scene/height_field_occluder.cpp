#include "vantage/scene/height_field_occluder.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "vantage/core/error.hpp"

namespace vantage::scene {

namespace {
constexpr double kInfD = std::numeric_limits<double>::infinity();
constexpr float kNoSurface = -std::numeric_limits<float>::infinity();
}  // namespace

HeightFieldOccluder::HeightFieldOccluder(const geometry::HeightField& field, const Vec3& origin) : oz_(origin.z()) {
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
  // How far the spacing's guess of a cell can be from the float table's: the guess and the
  // table are both monotone, so their largest difference at the vertices (plus one for points
  // between them) bounds it everywhere.
  auto guess_slack = [](const std::vector<double>& v, double inv) {
    int slack = 0;
    for (std::size_t k = 0; k < v.size(); ++k) {
      const double g = std::floor((v[k] - v[0]) * inv);
      slack = std::max(slack, static_cast<int>(std::min(std::abs(g - static_cast<double>(k)), 1e6)));
    }
    return slack + 1;
  };
  guess_slack_ = std::max(guess_slack(xs_, inv_dx_), guess_slack(ys_, inv_dy_));
  zf_.resize(field.z.size());
  for (std::size_t k = 0; k < field.z.size(); ++k) {
    const float z = field.z[k];
    zf_[k] = std::isnan(z) ? z : static_cast<float>(static_cast<double>(z) - oz_);
  }

  // Level 1 straight from the vertices: block (bi, bj) holds cells 2bi..2bi+1 × 2bj..2bj+1. A
  // cell counts only when its four corners are valid (nodata cells are holes, as in the scene):
  // for the heights a hole is no surface (−inf), for the slopes it is unbounded (+inf), since
  // a segment may pass under the surface through a hole and the slope bound says nothing there.
  zmax_ = -kInfD;
  const int w = (ncx_ + 1) / 2, h = (ncy_ + 1) / 2;
  std::vector<float> hl1(static_cast<std::size_t>(w) * h, kNoSurface), gl1(hl1.size(), 0.0f);
  for (int j = 0; j < ncy_; ++j)
    for (int i = 0; i < ncx_; ++i) {
      const double a = vz(i, j), b = vz(i + 1, j), c = vz(i + 1, j + 1), d = vz(i, j + 1);
      const std::size_t slot = static_cast<std::size_t>(j / 2) * w + i / 2;
      if (std::isnan(a) || std::isnan(b) || std::isnan(c) || std::isnan(d)) {
        gl1[slot] = std::numeric_limits<float>::infinity();
        continue;
      }
      const float m = static_cast<float>(std::max(std::max(a, b), std::max(c, d)));
      hl1[slot] = std::max(hl1[slot], m);
      gl1[slot] = std::max(gl1[slot], cell_slope(i, j, a, b, c, d));
      zmax_ = std::max(zmax_, static_cast<double>(m));
    }
  dilated_ = dilated_pyramid(std::move(hl1), w, h, level_w_);
  std::vector<int> same_widths;
  slope_ = dilated_pyramid(std::move(gl1), w, h, same_widths);
}

// An upper bound of the steepest gradient |∇z| of cell (i, j)'s two triangles (corners a = (i, j),
// b = (i+1, j), c = (i+1, j+1), d = (i, j+1), float frame), rounded up to a float with a relative
// margin far above the rounding of the double arithmetic that uses it.
float HeightFieldOccluder::cell_slope(int i, int j, double a, double b, double c, double d) const {
  const double iw = inv_w_[i], ih = inv_h_[j];
  auto norm = [](double gx, double gy) { return std::sqrt(gx * gx + gy * gy); };
  const double lower = norm((b - a) * iw, (d - a) * ih);  // s + u <= 1: z = a + s(b − a) + u(d − a)
  const double upper = norm((c - d) * iw, (c - b) * ih);  // s + u > 1: z = c + (1 − s)(d − c) + (1 − u)(b − c)
  // 2e-6 up, then to the nearest float (at most 6e-8 relative down): still at least 1e-6 up.
  return static_cast<float>(std::max(lower, upper) * (1.0 + 2e-6));
}

// The max pyramid over level 1 (w × h blocks of 2 × 2 cells) up to one block, each level then
// dilated by its 3 × 3 block neighbourhood: from any point of block b the segment may run on
// for at least one block's width in any direction under that one bound. `widths` gets the
// blocks per row of each level.
std::vector<std::vector<float>> HeightFieldOccluder::dilated_pyramid(std::vector<float> l1, int w, int h,
                                                                     std::vector<int>& widths) {
  std::vector<std::vector<float>> level;  // level[L − 1]: max over blocks of 2^L × 2^L cells
  level.push_back(std::move(l1));
  widths.assign(1, w);
  while (w > 1 || h > 1) {
    const int w2 = (w + 1) / 2, h2 = (h + 1) / 2;
    const std::vector<float>& lo = level.back();
    std::vector<float> up(static_cast<std::size_t>(w2) * h2, -std::numeric_limits<float>::infinity());
    for (int j = 0; j < h; ++j)
      for (int i = 0; i < w; ++i) {
        float& slot = up[static_cast<std::size_t>(j / 2) * w2 + i / 2];
        slot = std::max(slot, lo[static_cast<std::size_t>(j) * w + i]);
      }
    level.push_back(std::move(up));
    widths.push_back(w2);
    w = w2, h = h2;
  }
  std::vector<std::vector<float>> out;
  for (std::size_t l = 0; l < level.size(); ++l) {
    const int lw = widths[l], lh = static_cast<int>(level[l].size()) / lw;
    const std::vector<float>& lo = level[l];
    std::vector<float> rows(lo.size()), dil(lo.size());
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
    out.push_back(std::move(dil));
  }
  return out;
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

// Height of the segment (z = oz + t·dz) over the surface of cell (i, j) at parameter t, on the
// triangle of Scene's add_cell split that holds the point.
[[gnu::always_inline]] inline double HeightFieldOccluder::gap_at(int i, int j, const double (&z)[4], const Vec3& o, const Vec3& d,
                                                                 double oz, double dz, double t) const {
  const double s = (o.x() + t * d.x() - xs_[i]) * inv_w_[i], u = (o.y() + t * d.y() - ys_[j]) * inv_h_[j];
  const double zs =
      s + u <= 1.0 ? z[0] + s * (z[1] - z[0]) + u * (z[3] - z[0]) : z[2] + (1.0 - s) * (z[3] - z[2]) + (1.0 - u) * (z[1] - z[2]);
  return oz + t * dz - zs;
}

// The least and greatest height of the segment over the surface of cell (i, j) for t ∈ [t, te],
// and the height at te (`ge`): over one cell the surface under the segment is linear on each
// side of the cell's diagonal, and so is the segment, so the difference is piecewise linear
// with a break only where the segment crosses the diagonal: its extremes are at the entry, the
// exit or that crossing. Exact for the two triangles, with no epsilon. False for a nodata cell.
// z holds the corners (i, j), (i+1, j), (i+1, j+1), (i, j+1).
[[gnu::always_inline]] inline bool HeightFieldOccluder::cell_gaps(int i, int j, const double (&z)[4], const Vec3& o,
                                                                  const Vec3& d, double oz, double dz, double t, double te,
                                                                  double& lo, double& hi, double& ge) const {
  if (std::isnan(z[0]) || std::isnan(z[1]) || std::isnan(z[2]) || std::isnan(z[3])) return false;
  const double x0 = xs_[i], y0 = ys_[j];
  const double isx = inv_w_[i], isy = inv_h_[j];
  const double ga = gap_at(i, j, z, o, d, oz, dz, t), gb = gap_at(i, j, z, o, d, oz, dz, te);
  lo = std::min(ga, gb), hi = std::max(ga, gb), ge = gb;
  const double da = (o.x() + t * d.x() - x0) * isx + (o.y() + t * d.y() - y0) * isy - 1.0;
  const double db = (o.x() + te * d.x() - x0) * isx + (o.y() + te * d.y() - y0) * isy - 1.0;
  if ((da < 0.0) != (db < 0.0)) {
    const double gc = gap_at(i, j, z, o, d, oz, dz, t + (te - t) * (da / (da - db)));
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
    double lo, hi, ge;
    if (cell_gaps(i, j, {vz(i, j), vz(i + 1, j), vz(i + 1, j + 1), vz(i, j + 1)}, o, d, o.z(), d.z(), t, te, lo, hi, ge))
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
// dilated levels. A skip from the current point to where the segment leaves the 3 × 3
// neighbourhood of its level-L block is safe when either
// - the segment stays above that neighbourhood's highest vertex at both ends of the step, or
// - the segment is known to be above the surface at the current point (`above`) and rises
//   faster than the steepest triangle of the neighbourhood falls or climbs: along the step the
//   surface under it changes by at most that slope per metre, the segment by more, so the gap
//   between them only grows (a Lipschitz bound; rays from the ground up to a camera inside a
//   cone round the vertical rise faster than almost any terrain, and skip at once).
// Either way nothing there can touch it, and it has moved on by at least one cell (one block of
// level L, less the part of its own cell behind it). The next try is one level coarser (a
// rising ray clears ever more), a failed try one finer; where even level 1 fails, the current
// cell is tested exactly and the walk steps into the next cell. Cells are located on the float
// vertex table, so that a point within float rounding of a cell line may be placed in the cell
// behind: the neighbourhood still holds the whole step, and the step still ends at least one
// cell ahead. `above` needs a gap of more than kAboveM; it is set by an exact evaluation at the
// start, by every skip (each ends above the surface) and by each exact cell whose exit gap is
// clear.
template <class Count>
bool HeightFieldOccluder::walk(const Vec3& o, const Vec3& d, double t0, double t1, double margin_m, Count& count) const {
  Steps st;
  if (!clip(o, d, t0, t1, st)) return false;
  const int sx = st.sx, sy = st.sy;
  const double inv_x = st.inv_x, inv_y = st.inv_y;
  const double oz = o.z() - margin_m, dz = d.z();
  auto seg_z = [&](double t) { return oz + t * dz; };
  const double z_end = seg_z(t1);
  if (std::min(seg_z(t0), z_end) > zmax_) return false;
  // Horizontal metres per unit of t (not std::hypot: a library call that cost more than the
  // rest of a typical walk; no overflow at a DEM's scale, and the slope bounds carry a relative
  // margin far above this rounding).
  const double run = std::sqrt(d.x() * d.x() + d.y() * d.y());

  const int top = static_cast<int>(dilated_.size());
  int i = locate_x(o.x() + t0 * d.x()), j = locate_y(o.y() + t0 * d.y());
  bool above;
  {
    const double z[4] = {vz(i, j), vz(i + 1, j), vz(i + 1, j + 1), vz(i, j + 1)};
    above = !std::isnan(z[0] + z[1] + z[2] + z[3]) && gap_at(i, j, z, o, d, oz, dz, t0) > kAboveM;
  }
  int level = top;
  double t = t0;
  for (;;) {
    // Skips from the current point, coarsest first that holds.
    bool skipped = false;
    while (level >= 1) {
      const int bi = i >> level, bj = j >> level;
      const std::size_t b = static_cast<std::size_t>(bj) * level_w_[level - 1] + bi;
      const float m = dilated_[level - 1][b];
      const bool rises_clear = above && dz > static_cast<double>(slope_[level - 1][b]) * run;
      if (!rises_clear && !(seg_z(t) > m)) {
        --level;
        continue;
      }
      const int vx = sx > 0 ? std::min((bi + 2) << level, ncx_) : std::max((bi - 1) << level, 0);
      const int vy = sy > 0 ? std::min((bj + 2) << level, ncy_) : std::max((bj - 1) << level, 0);
      const double tx = sx != 0 ? (xs_[vx] - o.x()) * inv_x : kInfD;
      const double ty = sy != 0 ? (ys_[vy] - o.y()) * inv_y : kInfD;
      const double te = std::min(std::min(tx, ty), t1);
      if (!rises_clear && !(seg_z(te) > m)) {
        --level;
        continue;
      }
      count.skip(level);
      if (te >= t1) return false;
      t = te;
      i = locate_x(o.x() + t * d.x()), j = locate_y(o.y() + t * d.y());
      if (std::min(seg_z(t), z_end) > zmax_) return false;  // above everything from here on
      above = rises_clear || seg_z(t) - m > kAboveM;
      if (level < top) ++level;
      skipped = true;
      break;
    }
    if (skipped) continue;
    // Level 0: cell (i, j) exactly, from t to where the segment leaves it.
    count.cell();
    const double tx = sx > 0 ? (xs_[i + 1] - o.x()) * inv_x : (sx < 0 ? (xs_[i] - o.x()) * inv_x : kInfD);
    const double ty = sy > 0 ? (ys_[j + 1] - o.y()) * inv_y : (sy < 0 ? (ys_[j] - o.y()) * inv_y : kInfD);
    const double te = std::max(t, std::min(std::min(tx, ty), t1));
    const double z[4] = {vz(i, j), vz(i + 1, j), vz(i + 1, j + 1), vz(i, j + 1)};
    // Wholly above or wholly under the cell's four corners: no crossing here (and no division).
    const double zs_t = seg_z(t), zs_e = seg_z(te);
    const double seg_lo = std::min(zs_t, zs_e), seg_hi = std::max(zs_t, zs_e);
    const double zc_hi = std::max(std::max(z[0], z[1]), std::max(z[2], z[3]));
    if (seg_lo > zc_hi) {
      above = zs_e - zc_hi > kAboveM;
    } else if (seg_hi < std::min(std::min(z[0], z[1]), std::min(z[2], z[3]))) {
      above = false;
    } else {
      // A zero of the continuous piecewise-linear gap: the segment crosses or touches a
      // triangle. A segment wholly under the surface crosses nothing, as for Embree.
      double lo, hi, ge;
      const bool surface = cell_gaps(i, j, z, o, d, oz, dz, t, te, lo, hi, ge);
      count.exact();
      if (surface && lo <= 0.0 && hi >= 0.0) return true;
      above = surface && ge > kAboveM;
    }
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

namespace {
struct NoCount {
  void skip(int) {}
  void cell() {}
  void exact() {}
};
}  // namespace

bool HeightFieldOccluder::occluded(const Vec3& o, const Vec3& d, double t0, double t1, double margin_m) const {
  NoCount none;
  return walk(o, d, t0, t1, margin_m, none);
}

HeightFieldOccluder::WalkSteps HeightFieldOccluder::walk_steps(const Vec3& o, const Vec3& d, double t0, double t1) const {
  struct Counter {
    WalkSteps s;
    void skip(int) { ++s.skips; }
    void cell() { ++s.cells; }
    void exact() { ++s.exact_tests; }
  } c;
  c.s.occluded = walk(o, d, t0, t1, 0.0, c);
  return c.s;
}

// The steepest triangle within the 3 × 3 neighbourhood of the smallest pyramid block whose
// neighbourhood holds cells [i0, i1] × [j0, j1]: a bound of the slope under any segment that
// stays inside that box.
float HeightFieldOccluder::slope_bound(int i0, int i1, int j0, int j1) const {
  const int top = static_cast<int>(slope_.size());
  for (int level = 1; level <= top; ++level) {
    const int a = i0 >> level, b = i1 >> level, c = j0 >> level, e = j1 >> level;
    if (b - a > 2 || e - c > 2) continue;
    const int w = level_w_[level - 1];
    const int h = static_cast<int>(slope_[level - 1].size()) / w;
    // The middle block: its neighbourhood spans one block either side of it.
    const int bi = std::min(b - a == 2 ? a + 1 : a, w - 1), bj = std::min(e - c == 2 ? c + 1 : c, h - 1);
    return slope_[level - 1][static_cast<std::size_t>(bj) * w + bi];
  }
  return slope_.back().front();
}

double HeightFieldOccluder::height_at(double x, double y) const {
  if (!(x >= xs_.front() && x <= xs_.back() && y >= ys_.front() && y <= ys_.back())) return NAN;
  const int i = locate_x(x), j = locate_y(y);
  const double z[4] = {vz(i, j), vz(i + 1, j), vz(i + 1, j + 1), vz(i, j + 1)};
  if (std::isnan(z[0] + z[1] + z[2] + z[3])) return NAN;
  return -gap_at(i, j, z, Vec3(x, y, 0.0), Vec3::Zero(), 0.0, 0.0, 0.0);
}

float HeightFieldOccluder::slope_bound_box(double xlo, double ylo, double xhi, double yhi) const {
  // An empty box (a packet with no lane) gets no bound either.
  if (!(xlo >= xs_.front() && xhi <= xs_.back() && ylo >= ys_.front() && yhi <= ys_.back() && xlo <= xhi && ylo <= yhi))
    return std::numeric_limits<float>::infinity();
  // The cells from the spacing's guess, widened by the guess's slack and one cell for points on
  // a cell line.
  const int w = guess_slack_ + 1;
  return slope_bound(std::max(static_cast<int>((xlo - xs_[0]) * inv_dx_) - w, 0),
                     std::min(static_cast<int>((xhi - xs_[0]) * inv_dx_) + w, ncx_ - 1),
                     std::max(static_cast<int>((ylo - ys_[0]) * inv_dy_) - w, 0),
                     std::min(static_cast<int>((yhi - ys_[0]) * inv_dy_) + w, ncy_ - 1));
}

void HeightFieldOccluder::occluded16(const PacketMask16& mask, RayPacket16& p) const {
  // First one slope bound for the whole packet: the steepest triangle near the box of its
  // segments. A lane whose segment lies over the grid, starts above the surface and rises faster
  // than that cannot meet the surface, by the same Lipschitz argument as the walk's slope skips:
  // rays from a bucket of ground samples up to a camera in a cone round the vertical nearly all
  // pass, at a fraction of a walk's cost. The others are walked. (A test of the bundle's upper
  // part against the height pyramid cost more than it saved; measured with bench --dem: 0.058
  // vs 0.061 ms per camera.)
  const double xlo = xs_.front(), xhi = xs_.back(), ylo = ys_.front(), yhi = ys_.back();
  double bx0 = kInfD, bx1 = -kInfD, by0 = kInfD, by1 = -kInfD;
  const std::size_t row = static_cast<std::size_t>(ncx_ + 1);
  for (int k = 0; k < 16; ++k) {
    if (mask.valid[k] == 0) continue;
    const double t0 = p.tnear[k], t1 = p.tfar[k];
    const double xa = p.org_x[k] + t0 * p.dir_x[k], ya = p.org_y[k] + t0 * p.dir_y[k];
    const double xb = p.org_x[k] + t1 * p.dir_x[k], yb = p.org_y[k] + t1 * p.dir_y[k];
    bx0 = std::min(bx0, std::min(xa, xb)), bx1 = std::max(bx1, std::max(xa, xb));
    by0 = std::min(by0, std::min(ya, yb)), by1 = std::max(by1, std::max(ya, yb));
    // Each lane reads the heights of its first cell, a cache miss on a large DEM: those lines
    // are fetched for all lanes now, so that the misses overlap instead of following one another.
    const int i = std::clamp(static_cast<int>((xa - xlo) * inv_dx_), 0, ncx_ - 1);
    const int j = std::clamp(static_cast<int>((ya - ylo) * inv_dy_), 0, ncy_ - 1);
    const float* z = zf_.data() + static_cast<std::size_t>(j) * row + static_cast<std::size_t>(i);
    __builtin_prefetch(z);
    __builtin_prefetch(z + row);
  }
  // Only a box over the grid gets a bound (a lane off it is walked).
  const bool over = bx0 >= xlo && bx1 <= xhi && by0 >= ylo && by1 <= yhi && bx0 <= bx1 && by0 <= by1;
  const double slope = over ? slope_bound_box(bx0, by0, bx1, by1) : kInfD;
  for (int k = 0; k < 16; ++k) {
    if (mask.valid[k] == 0) continue;
    const Vec3 o(p.org_x[k], p.org_y[k], p.org_z[k]), d(p.dir_x[k], p.dir_y[k], p.dir_z[k]);
    const double t0 = p.tnear[k], t1 = p.tfar[k];
    if (over && t0 <= t1 && d.z() > slope * std::sqrt(d.x() * d.x() + d.y() * d.y())) {
      const int i = locate_x(o.x() + t0 * d.x()), j = locate_y(o.y() + t0 * d.y());
      const double z[4] = {vz(i, j), vz(i + 1, j), vz(i + 1, j + 1), vz(i, j + 1)};
      if (!std::isnan(z[0] + z[1] + z[2] + z[3]) && gap_at(i, j, z, o, d, o.z(), d.z(), t0) > kAboveM) continue;
    }
    if (occluded(o, d, t0, t1, 0.0)) p.tfar[k] = -std::numeric_limits<float>::infinity();
  }
}

std::size_t HeightFieldOccluder::memory_bytes() const {
  std::size_t n = (xs_.size() + ys_.size() + inv_w_.size() + inv_h_.size()) * sizeof(double) + zf_.size() * sizeof(float);
  for (const auto& l : dilated_) n += l.size() * sizeof(float);
  for (const auto& l : slope_) n += l.size() * sizeof(float);
  return n;
}

}  // namespace vantage::scene
