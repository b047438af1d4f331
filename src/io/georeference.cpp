#include "vantage/io/georeference.hpp"

#include <proj.h>

#include <algorithm>
#include <cmath>
#include <mutex>

#include "vantage/core/error.hpp"

namespace vantage::io {
namespace {

/// Heights must come out of the horizontal operation as they went in; anything above this is a
/// vertical transformation we refuse to apply silently.
constexpr double kHeightPassTolerance_m = 1e-6;

struct PjDeleter {
  void operator()(PJ* p) const { proj_destroy(p); }
};
using PjPtr = std::unique_ptr<PJ, PjDeleter>;

struct ContextDeleter {
  void operator()(PJ_CONTEXT* c) const { proj_context_destroy(c); }
};
using ContextPtr = std::unique_ptr<PJ_CONTEXT, ContextDeleter>;

std::string proj_error(PJ_CONTEXT* ctx) {
  const int err = proj_context_errno(ctx);
  const char* text = err ? proj_context_errno_string(ctx, err) : nullptr;
  return text ? text : "unknown error";
}

bool is_geographic_type(PJ_TYPE t) {
  return t == PJ_TYPE_GEOGRAPHIC_CRS || t == PJ_TYPE_GEOGRAPHIC_2D_CRS || t == PJ_TYPE_GEOGRAPHIC_3D_CRS;
}

/// A bare PROJ string ("+proj=utm +zone=10") is an operation, not a CRS, unless it says so.
PjPtr create_crs(PJ_CONTEXT* ctx, const std::string& crs) {
  PjPtr pj(proj_create(ctx, crs.c_str()));
  if (pj && !proj_is_crs(pj.get()) && crs.find("proj=") != std::string::npos && crs.find("type=crs") == std::string::npos) {
    pj.reset(proj_create(ctx, (crs + " +type=crs").c_str()));
  }
  return pj;
}

}  // namespace

struct Georeference::Impl {
  ContextPtr ctx;
  PjPtr crs;
  PjPtr horizontal;  // the CRS itself, or the horizontal part of a compound CRS
  PjPtr vertical;    // the vertical part of a compound CRS, else null
  PjPtr op;          // WGS84 (lon, lat) -> horizontal (E, N), axis order normalised
  std::mutex mutex;  // a PJ is not safe to use from two threads at once

  PJ_COORD trans(PJ_DIRECTION dir, double a, double b, double h) {
    std::lock_guard<std::mutex> lock(mutex);
    proj_errno_reset(op.get());
    return proj_trans(op.get(), dir, proj_coord(a, b, h, HUGE_VAL));
  }
};

Georeference::Georeference(const std::string& crs, const Vec3& origin_crs)
    : definition_(crs), origin_(origin_crs), impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  m.ctx.reset(proj_context_create());
  if (!m.ctx) throw Error(ErrorCategory::kInternal, "cannot create a PROJ context");
  proj_log_level(m.ctx.get(), PJ_LOG_NONE);  // errors reach the user through our exception
  PJ_CONTEXT* ctx = m.ctx.get();

  m.crs = create_crs(ctx, crs);
  if (!m.crs || !proj_is_crs(m.crs.get())) {
    throw Error(ErrorCategory::kInput, "unknown CRS '" + crs + "' (PROJ: " + proj_error(ctx) + ")");
  }
  PJ_TYPE type = proj_get_type(m.crs.get());
  if (type == PJ_TYPE_COMPOUND_CRS) {
    m.horizontal.reset(proj_crs_get_sub_crs(ctx, m.crs.get(), 0));
    m.vertical.reset(proj_crs_get_sub_crs(ctx, m.crs.get(), 1));
  } else {
    m.horizontal.reset(proj_clone(ctx, m.crs.get()));
  }
  if (!m.horizontal) throw Error(ErrorCategory::kInput, "CRS '" + crs + "' has no horizontal component");
  type = proj_get_type(m.horizontal.get());
  if (type == PJ_TYPE_BOUND_CRS) {
    PjPtr base(proj_get_source_crs(ctx, m.horizontal.get()));
    if (base) type = proj_get_type(base.get());
  }
  if (type == PJ_TYPE_GEOCENTRIC_CRS || type == PJ_TYPE_VERTICAL_CRS) {
    throw Error(ErrorCategory::kInput, "CRS '" + crs + "' is " + (type == PJ_TYPE_VERTICAL_CRS ? "vertical-only" : "geocentric") +
                                           "; give a projected CRS (e.g. a UTM zone) for the input");
  }

  PjPtr wgs84(proj_create(ctx, "EPSG:4326"));
  PjPtr raw(wgs84 ? proj_create_crs_to_crs_from_pj(ctx, wgs84.get(), m.horizontal.get(), nullptr, nullptr) : nullptr);
  if (raw) m.op.reset(proj_normalize_for_visualization(ctx, raw.get()));
  if (!m.op) {
    throw Error(ErrorCategory::kInput, "no transformation from WGS84 to CRS '" + crs + "' (PROJ: " + proj_error(ctx) + ")");
  }

  // Probe one point inside the CRS's area of use (else the origin) at two heights: the
  // horizontal operation must leave heights alone, since we pass them through by design.
  double west = 0, south = 0, east = 0, north = 0;
  double lon = 0, lat = 0;
  if (proj_get_area_of_use(ctx, m.horizontal.get(), &west, &south, &east, &north, nullptr) && west > -1000) {
    if (east < west) east += 360.0;  // an area that crosses the antimeridian
    lon = 0.5 * (west + east);
    lat = 0.5 * (south + north);
    if (lon > 180.0) lon -= 360.0;
  } else {
    const PJ_COORD o = m.trans(PJ_INV, origin_.x(), origin_.y(), 0.0);
    if (std::isfinite(o.xyz.x) && std::isfinite(o.xyz.y) && std::fabs(o.xyz.y) <= 90.0) {
      lon = o.xyz.x;
      lat = o.xyz.y;
    }
  }
  for (const double h : {0.0, 1000.0}) {
    const PJ_COORD out = m.trans(PJ_FWD, lon, lat, h);
    if (std::isfinite(out.xyz.z) && std::fabs(out.xyz.z - h) > kHeightPassTolerance_m) {
      throw Error(ErrorCategory::kInput, "CRS '" + crs + "': PROJ's transformation from WGS84 would change heights by " +
                                             std::to_string(out.xyz.z - h) +
                                             " m; vantage passes heights through unchanged (metres above the input's vertical "
                                             "datum, taken as AMSL) and applies no geoid model. Give a 2D CRS");
    }
  }
}

Georeference::~Georeference() = default;
Georeference::Georeference(const Georeference& other) : Georeference(other.definition_, other.origin_) {}
Georeference& Georeference::operator=(const Georeference& other) {
  if (this != &other) *this = Georeference(other);
  return *this;
}
Georeference::Georeference(Georeference&& other) noexcept = default;
Georeference& Georeference::operator=(Georeference&& other) noexcept = default;

Vec3 Georeference::local_from_wgs84(double lat_deg, double lon_deg, double h_m) const {
  if (!(std::fabs(lat_deg) <= 90.0) || !(std::fabs(lon_deg) <= 360.0)) {
    throw Error(ErrorCategory::kInput,
                "latitude/longitude out of range: " + std::to_string(lat_deg) + ", " + std::to_string(lon_deg));
  }
  const PJ_COORD out = impl_->trans(PJ_FWD, lon_deg, lat_deg, h_m);
  if (!std::isfinite(out.xyz.x) || !std::isfinite(out.xyz.y)) {
    throw Error(ErrorCategory::kInput,
                "cannot transform lat " + std::to_string(lat_deg) + ", lon " + std::to_string(lon_deg) + " into " + crs_name());
  }
  // h passes through (see the header): only the horizontal part comes from PROJ.
  return Vec3(out.xyz.x, out.xyz.y, h_m) - origin_;
}

Vec3 Georeference::wgs84_from_local(const Vec3& p_local) const {
  const Vec3 p = crs_from_local(p_local);
  const PJ_COORD out = impl_->trans(PJ_INV, p.x(), p.y(), p.z());
  if (!std::isfinite(out.lpz.lam) || !std::isfinite(out.lpz.phi)) {
    throw Error(ErrorCategory::kInput, "cannot transform local point (" + std::to_string(p_local.x()) + ", " +
                                           std::to_string(p_local.y()) + ") from " + crs_name() + " to WGS84");
  }
  // Normalised for visualisation: x = longitude, y = latitude, in degrees.
  return Vec3(out.xyz.y, out.xyz.x, p.z());
}

std::vector<Vec2> Georeference::local_from_other_crs(const std::string& other_crs, const std::vector<Vec2>& points) const {
  Impl& m = *impl_;
  std::lock_guard<std::mutex> lock(m.mutex);
  PJ_CONTEXT* ctx = m.ctx.get();
  PjPtr src = create_crs(ctx, other_crs);
  if (!src || !proj_is_crs(src.get()))
    throw Error(ErrorCategory::kInput, "unknown CRS '" + other_crs + "' (PROJ: " + proj_error(ctx) + ")");
  PjPtr raw(proj_create_crs_to_crs_from_pj(ctx, src.get(), m.horizontal.get(), nullptr, nullptr));
  PjPtr op(raw ? proj_normalize_for_visualization(ctx, raw.get()) : nullptr);
  if (!op)
    throw Error(ErrorCategory::kInput,
                "no transformation from '" + other_crs + "' to " + crs_name() + " (PROJ: " + proj_error(ctx) + ")");
  std::vector<Vec2> out;
  out.reserve(points.size());
  for (const Vec2& q : points) {
    proj_errno_reset(op.get());
    const PJ_COORD c = proj_trans(op.get(), PJ_FWD, proj_coord(q.x(), q.y(), 0.0, HUGE_VAL));
    if (!std::isfinite(c.xy.x) || !std::isfinite(c.xy.y))
      throw Error(ErrorCategory::kInput, "cannot transform (" + std::to_string(q.x()) + ", " + std::to_string(q.y()) +
                                             ") from '" + other_crs + "' into " + crs_name());
    out.emplace_back(c.xy.x - origin_.x(), c.xy.y - origin_.y());
  }
  return out;
}

std::string Georeference::crs_name() const {
  const char* name = proj_get_name(impl_->crs.get());
  return name ? name : definition_;
}

bool Georeference::is_geographic() const {
  PJ_TYPE type = proj_get_type(impl_->horizontal.get());
  if (type == PJ_TYPE_BOUND_CRS) {
    PjPtr base(proj_get_source_crs(impl_->ctx.get(), impl_->horizontal.get()));
    if (base) type = proj_get_type(base.get());
  }
  return is_geographic_type(type);
}

std::optional<std::string> Georeference::vertical_crs_name() const {
  if (!impl_->vertical) return std::nullopt;
  const char* name = proj_get_name(impl_->vertical.get());
  return std::string(name ? name : "unnamed vertical CRS");
}

std::string Georeference::operation_name() const {
  const char* name = proj_get_name(impl_->op.get());
  return name ? name : "";
}

std::array<double, 4> geographic_bounds(const Georeference& g, const Vec2& lo, const Vec2& hi) {
  std::array<double, 4> b{INFINITY, INFINITY, -INFINITY, -INFINITY};
  for (const Vec3& c : {Vec3(lo.x(), lo.y(), 0), Vec3(hi.x(), hi.y(), 0), Vec3(lo.x(), hi.y(), 0), Vec3(hi.x(), lo.y(), 0)}) {
    const Vec3 ll = g.wgs84_from_local(c);
    b[0] = std::min(b[0], ll.x()), b[1] = std::min(b[1], ll.y()), b[2] = std::max(b[2], ll.x()), b[3] = std::max(b[3], ll.y());
  }
  return b;
}

}  // namespace vantage::io
