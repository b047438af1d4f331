#include "vantage/coverage/return_to_home.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "vantage/core/clock.hpp"
#include "vantage/core/error.hpp"
#include "vantage/core/parallel.hpp"

namespace vantage::coverage {

namespace {

// The raster the way home is checked on stays under this many cells (a 2 km square at 1 m).
constexpr double kMaxCells = 4e6;
constexpr std::size_t kMaxPiecesPerLeg = 40'000;
constexpr double kFinestCell_m = 0.5;

// The top surface on a raster, each cell raised to the least altitude a point above it may fly
// at and keep `clearance_m` to every surface point of the cells around: over a cell q at
// horizontal distance r ≤ clearance, height z_q + sqrt(clearance² − r²).
struct RaisedSurface {
  struct Offset {
    int di, dj;
    double up;
  };
  double x0 = 0, y0 = 0, cell = 1;
  int nx = 0, ny = 0;
  std::vector<double> top;    // the surface, -inf where there is none
  std::vector<Offset> disc;   // the cells within the clearance and what each raises its neighbour by
  std::vector<double> bound;  // per cell: ≥ its raised height (the square around it, flat, + clearance)
  std::vector<double> z;      // raised heights of every cell, when computed (raise_all); else on demand

  // The raised height of cell (i, j): as raise_all computes it (max is exact: any order agrees).
  double raised(int i, int j) const {
    if (!z.empty()) return z[static_cast<std::size_t>(j) * nx + i];
    double best = -INFINITY;
    for (const Offset& o : disc) {
      const int ii = i + o.di, jj = j + o.dj;
      if (ii >= 0 && jj >= 0 && ii < nx && jj < ny) best = std::max(best, top[static_cast<std::size_t>(jj) * nx + ii] + o.up);
    }
    return best;
  }

  // Highest value(i, j) over the cells the segment a → b (horizontal) crosses: every cell it
  // touches (a DDA walk).
  template <class Value>
  double max_along(const Vec2& a, const Vec2& b, Value value) const {
    const double fx = (a.x() - x0) / cell, fy = (a.y() - y0) / cell;
    const double gx = (b.x() - x0) / cell, gy = (b.y() - y0) / cell;
    int i = std::clamp(static_cast<int>(std::floor(fx)), 0, nx - 1), j = std::clamp(static_cast<int>(std::floor(fy)), 0, ny - 1);
    const int ie = std::clamp(static_cast<int>(std::floor(gx)), 0, nx - 1),
              je = std::clamp(static_cast<int>(std::floor(gy)), 0, ny - 1);
    const double dx = gx - fx, dy = gy - fy;
    const int si = dx > 0 ? 1 : -1, sj = dy > 0 ? 1 : -1;
    const double tdx = dx != 0 ? std::abs(1.0 / dx) : INFINITY, tdy = dy != 0 ? std::abs(1.0 / dy) : INFINITY;
    double tx = dx != 0 ? ((dx > 0 ? std::floor(fx) + 1 - fx : fx - std::floor(fx)) * tdx) : INFINITY;
    double ty = dy != 0 ? ((dy > 0 ? std::floor(fy) + 1 - fy : fy - std::floor(fy)) * tdy) : INFINITY;
    double best = value(i, j);
    for (int guard = 0; (i != ie || j != je) && guard < nx + ny + 2; ++guard) {
      if (tx < ty) {
        i += si, tx += tdx;
      } else {
        j += sj, ty += tdy;
      }
      if (i < 0 || j < 0 || i >= nx || j >= ny) break;
      best = std::max(best, value(i, j));
    }
    return best;
  }
  double max_raised_along(const Vec2& a, const Vec2& b) const {
    return max_along(a, b, [this](int i, int j) { return raised(i, j); });
  }
  double max_bound_along(const Vec2& a, const Vec2& b) const {
    return max_along(a, b, [this](int i, int j) { return bound[static_cast<std::size_t>(j) * nx + i]; });
  }

  // Every cell's raised height at once: one pass per disc offset over each row (the inner loop
  // vectorises). Worth it when the walks home would visit more cells than the raster has.
  void raise_all() {
    z.assign(top.size(), -INFINITY);
    parallel_for(static_cast<std::size_t>(ny), 16, [&](std::size_t jb, std::size_t je) {
      for (std::size_t j = jb; j < je; ++j) {
        double* dst = &z[j * nx];
        for (const Offset& o : disc) {
          const long jj = static_cast<long>(j) + o.dj;
          if (jj < 0 || jj >= ny) continue;
          const double* src = &top[static_cast<std::size_t>(jj) * nx];
          const int i0 = std::max(0, -o.di), i1 = std::min(nx, nx - o.di);
          for (int i = i0; i < i1; ++i) dst[i] = std::max(dst[i], src[i + o.di] + o.up);
        }
      }
    });
  }
};

// Max of `in` over the square of ±reach cells around each cell (clamped at the edges): rows
// elementwise over the window's rows, then along each row; contiguous inner loops that vectorise.
std::vector<double> square_max(const std::vector<double>& in, int nx, int ny, int reach) {
  std::vector<double> cols(in.size(), -INFINITY), out(in.size(), -INFINITY);
  parallel_for(static_cast<std::size_t>(ny), 16, [&](std::size_t jb, std::size_t je) {
    for (std::size_t j = jb; j < je; ++j) {
      double* dst = &cols[j * nx];
      const long j0 = std::max(0L, static_cast<long>(j) - reach), j1 = std::min<long>(ny - 1, static_cast<long>(j) + reach);
      for (long jj = j0; jj <= j1; ++jj) {
        const double* src = &in[static_cast<std::size_t>(jj) * nx];
        for (int i = 0; i < nx; ++i) dst[i] = std::max(dst[i], src[i]);
      }
      double* row = &out[j * nx];
      for (int d = -reach; d <= reach; ++d) {
        const int i0 = std::max(0, -d), i1 = std::min(nx, nx - d);
        for (int i = i0; i < i1; ++i) row[i] = std::max(row[i], dst[i + d]);
      }
    }
  });
  return out;
}

RaisedSurface raised_surface(const scene::Scene& scene, const Aabb3& box, double cell, double clearance, const Target* heights) {
  RaisedSurface r;
  const double margin = clearance + cell;
  r.x0 = box.min.x() - margin, r.y0 = box.min.y() - margin, r.cell = cell;
  // On the target's grid when there is one: its cells' heights are already traced.
  int ti0 = 0, tj0 = 0;  // target cell of raster cell (0, 0)
  if (heights) {
    ti0 = static_cast<int>(std::floor((r.x0 - heights->x0) / cell));
    tj0 = static_cast<int>(std::floor((r.y0 - heights->y0) / cell));
    r.x0 = heights->x0 + ti0 * cell, r.y0 = heights->y0 + tj0 * cell;
  }
  r.nx = std::max(1, static_cast<int>(std::ceil((box.max.x() + margin - r.x0) / cell)));
  r.ny = std::max(1, static_cast<int>(std::ceil((box.max.y() + margin - r.y0) / cell)));
  const std::size_t n = static_cast<std::size_t>(r.nx) * r.ny;
  std::vector<double> top(n, NAN);
  std::vector<std::size_t> traced;  // cells the target does not hold
  for (int j = 0; j < r.ny; ++j)
    for (int i = 0; i < r.nx; ++i) {
      const std::size_t c = static_cast<std::size_t>(j) * r.nx + i;
      const int ti = ti0 + i, tj = tj0 + j;
      if (heights && ti >= 0 && tj >= 0 && ti < heights->nx && tj < heights->ny) {
        const std::size_t tc = static_cast<std::size_t>(tj) * heights->nx + ti;
        if (heights->cell_state[tc] == CellState::kTarget) {
          top[c] = heights->z[static_cast<std::size_t>(heights->cell_sample[tc])];
          continue;
        }
        if (heights->cell_state[tc] == CellState::kNoSurface) continue;  // traced: nothing there
      }
      traced.push_back(c);
    }
  {
    const std::size_t m = traced.size();
    std::vector<double> xs(m), ys(m), zs(m);
    std::vector<float> nx(m), ny(m), nz(m);
    for (std::size_t k = 0; k < m; ++k) {
      xs[k] = r.x0 + (static_cast<double>(traced[k] % r.nx) + 0.5) * cell;
      ys[k] = r.y0 + (static_cast<double>(traced[k] / r.nx) + 0.5) * cell;
    }
    scene.top_surface_many(m, xs.data(), ys.data(), zs.data(), nx.data(), ny.data(), nz.data());
    for (std::size_t k = 0; k < m; ++k) top[traced[k]] = zs[k];
  }
  const int reach = static_cast<int>(std::floor(clearance / cell));
  for (int dj = -reach; dj <= reach; ++dj)
    for (int di = -reach; di <= reach; ++di) {
      const double d = cell * std::hypot(di, dj);
      if (d <= clearance) r.disc.push_back({di, dj, std::sqrt(clearance * clearance - d * d)});
    }
  for (double& z : top)
    if (std::isnan(z)) z = -INFINITY;  // no surface: nothing to keep clear of
  // The bound: every disc offset lies in the square of ±reach and raises by at most the
  // clearance (the margin covers sqrt's last-bit rounding), so a way home whose bound stays
  // below the aircraft needs nothing the exact raised cells would tell.
  r.bound = square_max(top, r.nx, r.ny, reach);
  for (double& b : r.bound) b += clearance * (1.0 + 1e-12) + 1e-9;
  r.top = std::move(top);
  return r;
}

}  // namespace

const char* rth_behaviour_name(RthBehaviour b) {
  switch (b) {
    case RthBehaviour::kClimbThenReturn: return "climb-then-return";
  }
  return "climb-then-return";
}

RthBehaviour parse_rth_behaviour(const std::string& name) {
  if (name == "climb-then-return") return RthBehaviour::kClimbThenReturn;
  throw_usage_error("`rth` must be climb-then-return (the ArduPilot RTL / PX4 Return default)");
}

void RthSettings::validate() const {
  if (!(altitude_m > 0.0) || !std::isfinite(altitude_m))
    throw_usage_error("`rth_altitude` must be a positive number of metres above home");
  if (!(clearance_m >= 0.0) || !std::isfinite(clearance_m)) throw_usage_error("`clearance_m` must be 0 or more metres");
  if (!(step_m > 0.0) || !std::isfinite(step_m)) throw_usage_error("`los_step` must be a positive number of metres");
  if (!(cell_m >= 0.0) || !std::isfinite(cell_m)) throw_usage_error("the RTH raster cell must be 0 or more metres");
}

ReturnToHome return_to_home(const scene::Scene& scene, const std::vector<Vec3>& wps, bool closed, const Vec3& home,
                            const RthSettings& s, const Target* heights) {
  s.validate();
  const auto t0 = std::chrono::steady_clock::now();
  ReturnToHome out;
  out.home = home;
  out.settings = s;
  if (wps.empty()) return out;
  // Samples along the legs (a single waypoint is one sample).
  std::vector<RthSample> samples;
  std::vector<double> weight;  // length each sample stands for
  const std::size_t legs = wps.size() < 2 ? 0 : closed ? wps.size() : wps.size() - 1;
  for (std::size_t l = 0; l < legs; ++l) {
    const Vec3 a = wps[l], c = wps[(l + 1) % wps.size()];
    const double L = (c - a).norm();
    const std::size_t pieces = std::clamp<std::size_t>(static_cast<std::size_t>(std::ceil(L / s.step_m)), 1, kMaxPiecesPerLeg);
    // A leg's first sample is the previous leg's last: trapezoid weights, each piece's length
    // split between its two ends.
    if (l == 0) samples.push_back({}), samples.back().at = a, weight.push_back(0.0);
    const double piece = L / static_cast<double>(pieces);
    for (std::size_t k = 1; k <= pieces; ++k) {
      RthSample r;
      r.at = a + (static_cast<double>(k) / static_cast<double>(pieces)) * (c - a);
      r.leg = l;
      samples.push_back(r);
      weight.back() += 0.5 * piece;
      weight.push_back(0.5 * piece);
    }
  }
  if (samples.empty()) {
    RthSample r;
    r.at = wps.front();
    samples.push_back(r);
    weight.push_back(1.0);
  }
  Aabb3 box;
  auto grow = [&](const Vec3& p) { box.min = box.min.cwiseMin(p), box.max = box.max.cwiseMax(p); };
  grow(home);
  for (const auto& r : samples) grow(r.at);
  const double area =
      std::max(1.0, (box.max.x() - box.min.x() + 2 * s.clearance_m) * (box.max.y() - box.min.y() + 2 * s.clearance_m));
  // The target's cells are reused unless they are finer than kFinestCell_m or too many: the
  // clearance disc costs (clearance / cell)² per cell.
  if (heights && !(heights->is_raster() && heights->row0 == 0 && heights->resolution_m >= kFinestCell_m &&
                   area / (heights->resolution_m * heights->resolution_m) <= kMaxCells))
    heights = nullptr;
  out.cell_m = heights        ? heights->resolution_m
               : s.cell_m > 0 ? s.cell_m
                              : std::max({std::min(s.step_m, 1.0), kFinestCell_m, std::sqrt(area / kMaxCells)});
  const auto r0 = std::chrono::steady_clock::now();
  RaisedSurface raised = raised_surface(scene, box, out.cell_m, s.clearance_m, heights);
  out.raster_seconds = seconds_since(r0);
  const double floor_z = home.z() + s.altitude_m;
  const Vec2 home_xy = home.head<2>();
  // First the bound: where the aircraft flies above it all the way home, the exact raised cells
  // cannot change the answer (required ≤ bound ≤ its altitude ≤ the return altitude).
  std::vector<char> exact(samples.size(), 1);
  parallel_for(samples.size(), 256, [&](std::size_t b, std::size_t e) {
    for (std::size_t k = b; k < e; ++k) {
      RthSample& r = samples[k];
      r.return_z = std::max(r.at.z(), floor_z);
      r.climb_blocked = r.return_z > r.at.z() && scene.occluded(r.at, Vec3(r.at.x(), r.at.y(), r.return_z));
      if (s.height_bound && r.at.z() >= raised.max_bound_along(r.at.head<2>(), home_xy)) {
        exact[k] = 0;
        r.required_z = NAN;  // not needed: filled in below if the record shows this sample
        r.unsafe = r.climb_blocked;
        r.safe_rth_altitude_m = 0.0;
      }
    }
  });
  // The rest walk the exact raised cells: on demand, or all at once when the walks would visit
  // more cells than the raster has (each costs the disc either way).
  double walk_cells = 0.0;
  for (std::size_t k = 0; k < samples.size(); ++k)
    if (exact[k]) walk_cells += (samples[k].at.head<2>() - home_xy).lpNorm<1>() / raised.cell + 1.0;
  if (!s.height_bound || walk_cells > double(raised.top.size())) raised.raise_all();
  parallel_for(samples.size(), 256, [&](std::size_t b, std::size_t e) {
    for (std::size_t k = b; k < e; ++k) {
      RthSample& r = samples[k];
      if (!exact[k]) continue;
      r.required_z = raised.max_raised_along(r.at.head<2>(), home_xy);
      r.unsafe = r.climb_blocked || r.return_z < r.required_z;
      r.safe_rth_altitude_m = r.at.z() >= r.required_z ? 0.0 : std::max(0.0, r.required_z - home.z());
    }
  });
  // Reduced in route order: the same on any thread count.
  double total = 0.0, unsafe_len = 0.0;
  bool have_worst = false;
  for (std::size_t k = 0; k < samples.size(); ++k) {
    const RthSample& r = samples[k];
    total += weight[k];
    if (r.unsafe) {
      ++out.unsafe_samples;
      unsafe_len += weight[k];
      if (out.unsafe.size() < ReturnToHome::kMaxListed) out.unsafe.push_back(r);
    }
    if (!have_worst || r.safe_rth_altitude_m > out.worst.safe_rth_altitude_m ||
        (r.unsafe && !out.worst.unsafe && r.safe_rth_altitude_m >= out.worst.safe_rth_altitude_m)) {
      out.worst = r;
      have_worst = true;
    }
    out.min_safe_rth_altitude_m = std::max(out.min_safe_rth_altitude_m, r.safe_rth_altitude_m);
  }
  // The samples the record shows get their exact required altitude, bounded or not.
  auto exact_required = [&](RthSample& r) {
    if (!std::isfinite(r.required_z)) r.required_z = raised.max_raised_along(r.at.head<2>(), home_xy);
  };
  exact_required(out.worst);
  for (auto& r : out.unsafe) exact_required(r);
  out.samples = samples.size();
  out.unsafe_share = total > 0 ? unsafe_len / total : (out.unsafe_samples > 0 ? 1.0 : 0.0);
  out.seconds = seconds_since(t0);
  return out;
}

}  // namespace vantage::coverage
