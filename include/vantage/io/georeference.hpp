#pragma once
/// Georeference: maps between WGS84 (lat, lon, h) and the local metric frame of an input.
///
/// The local frame is the input's CRS shifted by an origin: p_local = p_crs - origin. For a DEM
/// that is already in CRS coordinates the origin is zero; for a photogrammetry mesh it is where
/// the mesh's (0, 0, 0) lies in the CRS (the sidecar file below, or --crs/--origin).
///
/// Vertical assumption (read this before trusting a height): heights are never transformed.
/// Both h in WGS84 calls and z in the local frame are "metres above the vertical datum of the
/// input, taken as equal to AMSL"; h is *not* an ellipsoidal height. No geoid model is applied,
/// because PROJ silently skips one whose grid is missing (EGM2008 here), and a 30-50 m error in
/// z is worse than a stated assumption. A CRS whose horizontal transformation from WGS84 would
/// change heights is refused at construction.
#include <array>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "vantage/core/types.hpp"

namespace vantage::io {

class Georeference {
 public:
  /// `crs`: "EPSG:32610", WKT, or a PROJ string ("+proj=utm +zone=10 +datum=WGS84"); a
  /// compound CRS ("EPSG:28992+5709") is accepted, its vertical part only names the datum.
  /// `origin_crs`: where local (0, 0, 0) lies in the CRS, (E, N, U) in metres (lon, lat in
  /// degrees for a geographic CRS). Throws vantage::Error (kInput) for an unknown CRS, a
  /// geocentric one, or one whose transformation from WGS84 changes heights.
  explicit Georeference(const std::string& crs, const Vec3& origin_crs = Vec3::Zero());
  ~Georeference();
  Georeference(const Georeference& other);
  Georeference& operator=(const Georeference& other);
  Georeference(Georeference&& other) noexcept;
  Georeference& operator=(Georeference&& other) noexcept;

  /// WGS84 latitude/longitude (degrees) and height (m above the input's vertical datum, see the
  /// file comment) to local (x east, y north, z up) metres. Throws kInput when PROJ cannot
  /// transform the point. Thread-safe (serialised on an internal mutex); O(1).
  Vec3 local_from_wgs84(double lat_deg, double lon_deg, double h_m) const;

  /// Inverse of local_from_wgs84: returns (lat_deg, lon_deg, h_m). Thread-safe; O(1).
  Vec3 wgs84_from_local(const Vec3& p_local) const;

  /// Points (x, y) given in another CRS (EPSG code, WKT, PROJ string or OGC URN; geographic
  /// CRSs in longitude, latitude order as GeoJSON has them) to the local frame. Throws kInput
  /// for an unknown CRS, no transformation, or a point PROJ cannot transform. O(points).
  std::vector<Vec2> local_from_other_crs(const std::string& other_crs, const std::vector<Vec2>& points) const;

  /// Pure origin shifts between CRS coordinates and the local frame (no PROJ call).
  Vec3 local_from_crs(const Vec3& p_crs) const { return p_crs - origin_; }
  Vec3 crs_from_local(const Vec3& p_local) const { return p_local + origin_; }

  /// The CRS string this was built from (for the sidecar and reports).
  const std::string& definition() const { return definition_; }
  /// Where local (0, 0, 0) lies in the CRS.
  const Vec3& origin() const { return origin_; }
  /// PROJ's name of the CRS, e.g. "WGS 84 / UTM zone 10N".
  std::string crs_name() const;
  /// True for a geographic (lat/lon) CRS: its local x, y are then degrees, not metres, and
  /// callers that need a metric frame must refuse it.
  bool is_geographic() const;
  /// Name of the vertical CRS of a compound CRS (e.g. "NAVD88 height"), heights being taken as
  /// AMSL in it; nullopt for a horizontal-only CRS.
  std::optional<std::string> vertical_crs_name() const;
  /// Name of the horizontal operation PROJ chose from WGS84 (e.g. "UTM zone 10N"), for reports.
  std::string operation_name() const;

 private:
  struct Impl;
  std::string definition_;
  Vec3 origin_;
  std::unique_ptr<Impl> impl_;
};

/// The geographic bounds of the local XY box [lo, hi]: lat_min, lon_min, lat_max, lon_max
/// (degrees) over its four corners mapped to WGS84 (a box's edges bow little in lat/lon at the
/// sizes of a site). Throws as wgs84_from_local. O(1).
std::array<double, 4> geographic_bounds(const Georeference& georef, const Vec2& lo, const Vec2& hi);

/// The sidecar file that georeferences a mesh: `<mesh_path>.georef.json`, e.g.
/// `site.obj.georef.json` = {"crs": "EPSG:28992", "origin": [155000.0, 463000.0, 0.0]}.
/// "origin" (E, N[, U], CRS units) is optional and defaults to zero.
std::string georeference_sidecar_path(const std::string& mesh_path);

/// Reads the sidecar of `mesh_path`; nullopt when there is none. Throws vantage::Error (kInput)
/// naming the sidecar (and line, for malformed JSON) when it exists but is wrong.
std::optional<Georeference> read_georeference_sidecar(const std::string& mesh_path);

/// Writes the sidecar of `mesh_path` for `georef`, atomically.
void write_georeference_sidecar(const std::string& mesh_path, const Georeference& georef);

}  // namespace vantage::io
