#include "vantage/report/geopackage.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <map>

#include "gdal_support.hpp"
#include "gpkg_styles.hpp"
#include "vantage/core/error.hpp"
#include "vantage/coverage/audit.hpp"
#include "vantage/coverage/hole_remedy.hpp"
#include "vantage/io/atomic_file.hpp"
#include "vantage/report/audit_files.hpp"
#include "vantage/site/plan_source.hpp"

namespace vantage::report {

namespace {

// A camera's footprint circle as a polygon: 64 sides keep its area within 0.2 % of the circle's.
constexpr int kConeSides = 64;

struct FieldSpec {
  const char* name;
  OGRFieldType type;
  OGRFieldSubType subtype = OFSTNone;
};

// One layer of the package being written, and the file's name for its errors.
class LayerWriter {
 public:
  LayerWriter(GDALDataset& ds, const std::string& path, const char* name, const OGRSpatialReference* srs, OGRwkbGeometryType type,
              const std::vector<FieldSpec>& fields)
      : path_(path), name_(name) {
    char** opts = CSLSetNameValue(nullptr, "FID", "fid");
    layer_ = ds.CreateLayer(name, const_cast<OGRSpatialReference*>(srs), type, opts);
    CSLDestroy(opts);
    if (!layer_) throw_io_error(path, fmt::format("cannot create layer {}: {}", name, CPLGetLastErrorMsg()));
    for (const auto& f : fields) {
      OGRFieldDefn d(f.name, f.type);
      d.SetSubType(f.subtype);
      if (layer_->CreateField(&d) != OGRERR_NONE) throw_io_error(path, fmt::format("cannot create field {}.{}", name, f.name));
    }
  }
  // A new feature of this layer; add() writes it.
  std::unique_ptr<OGRFeature> feature() const { return std::make_unique<OGRFeature>(layer_->GetLayerDefn()); }
  void add(OGRFeature& f) {
    if (layer_->CreateFeature(&f) != OGRERR_NONE)
      throw_io_error(path_, fmt::format("cannot write a feature of layer {}: {}", name_, CPLGetLastErrorMsg()));
  }

 private:
  std::string path_;
  std::string name_;
  OGRLayer* layer_ = nullptr;
};

// Local frame → the site's CRS: a shift by the georeference's origin (GeoFrame::offset).
OGRPoint crs_point(const Vec3& p, const GeoFrame& geo) {
  const Vec3 q = p + geo.offset;
  return OGRPoint(q.x(), q.y(), q.z());
}

OGRLinearRing crs_ring(const std::vector<Vec2>& ring, const GeoFrame& geo) {
  OGRLinearRing r;
  for (const auto& v : ring) r.addPoint(v.x() + geo.offset.x(), v.y() + geo.offset.y());
  r.closeRings();
  return r;
}

OGRMultiPolygon crs_area(const geometry::MultiPolygon& area, const GeoFrame& geo) {
  OGRMultiPolygon mp;
  for (const auto& poly : area.polygons) {
    OGRPolygon p;
    OGRLinearRing outer = crs_ring(poly.outer, geo);
    p.addRing(&outer);
    for (const auto& h : poly.holes) {
      OGRLinearRing hole = crs_ring(h, geo);
      p.addRing(&hole);
    }
    mp.addGeometry(&p);
  }
  return mp;
}

void set_optional(OGRFeature& f, const char* field, const std::optional<double>& v) {
  if (v && std::isfinite(*v)) f.SetField(field, *v);
  else f.SetFieldNull(f.GetFieldIndex(field));
}

// The nadir GSD per metre of height: the frustum's pixel pitch over its focal length, else the optics'.
double gsd_cm_per_m(const coverage::VisibilityOptions& vis) {
  if (vis.frustum) return vis.frustum->pixel_pitch_um() * 1e-6 / (vis.frustum->focal_mm * 1e-3) * 100.0;
  return vis.optics.gsd_cm(1.0);
}

camera::Attitude attitude_of(const GpkgContent& c, std::size_t k) {
  return k < c.attitudes.size() ? c.attitudes[k] : camera::Attitude{};
}

void write_waypoints(GDALDataset& ds, const std::string& path, const OGRSpatialReference* srs, const GeoFrame& geo,
                     const GpkgContent& c) {
  std::vector<FieldSpec> fields = {{"index", OFTInteger},  {"name", OFTString},       {"seen_m2", OFTReal},
                                   {"unique_m2", OFTReal}, {"height_agl_m", OFTReal}, {"gsd_cm", OFTReal},
                                   {"yaw_deg", OFTReal},   {"pitch_deg", OFTReal},    {"roll_deg", OFTReal}};
  const bool tour = !c.visit.empty();
  if (tour) fields.push_back({"visit", OFTInteger}), fields.push_back({"uav", OFTInteger});
  LayerWriter layer(ds, path, "waypoints", srs, wkbPoint25D, fields);
  const io::SurfaceQuery ground = c.site->surface_query();
  const double gsd_per_m = gsd_cm_per_m(*c.visibility);
  const bool per_camera = c.cameras_are_waypoints && c.result && c.result->camera_seen_area_m2.size() == c.waypoints.size();
  for (std::size_t k = 0; k < c.waypoints.size(); ++k) {
    const Waypoint& w = c.waypoints[k];
    auto f = layer.feature();
    f->SetField("index", static_cast<int>(k + 1));
    f->SetField("name", fmt::format("WP{}", k + 1).c_str());
    set_optional(*f, "seen_m2", per_camera ? std::optional(c.result->camera_seen_area_m2[k]) : std::nullopt);
    set_optional(*f, "unique_m2", per_camera ? std::optional(c.result->camera_unique_area_m2[k]) : std::nullopt);
    const std::optional<double> z = ground(w.position.x(), w.position.y());
    const std::optional<double> agl = z ? std::optional(w.position.z() - *z) : std::nullopt;
    set_optional(*f, "height_agl_m", agl);
    set_optional(*f, "gsd_cm", agl && *agl > 0 ? std::optional(*agl * gsd_per_m) : std::nullopt);
    // The pose the audit used when the waypoints are its cameras, else the plan's own angles.
    if (c.cameras_are_waypoints && k < c.attitudes.size()) {
      const camera::Attitude a = c.attitudes[k];
      f->SetField("yaw_deg", a.yaw_deg), f->SetField("pitch_deg", a.pitch_deg), f->SetField("roll_deg", a.roll_deg);
    } else {
      set_optional(*f, "yaw_deg", w.yaw_deg), set_optional(*f, "pitch_deg", w.pitch_deg),
          set_optional(*f, "roll_deg", w.roll_deg);
    }
    if (tour) {
      f->SetField("visit", static_cast<int>(k < c.visit.size() ? c.visit[k] : 0));
      f->SetField("uav", static_cast<int>(k < c.uav.size() ? c.uav[k] : 0));
    }
    OGRPoint p = crs_point(w.position, geo);
    f->SetGeometry(&p);
    layer.add(*f);
  }
}

// The line-of-sight fields of a leg of the legs or sight_legs layer; unset when not measured.
const std::vector<FieldSpec>& sight_fields() {
  static const std::vector<FieldSpec> f = {{"los_lost_m", OFTReal},
                                           {"los_certified_share", OFTReal},
                                           {"max_distance_m", OFTReal},
                                           {"beyond_vlos_m", OFTReal},
                                           {"fresnel_share", OFTReal}};
  return f;
}

void set_sight_fields(OGRFeature& f, const coverage::LegSight* s, const coverage::LineOfSight* los) {
  const bool pilots = s && los && !los->pilots.empty(), radios = s && los && !los->radios.empty();
  set_optional(f, "los_lost_m", pilots ? std::optional(s->los_lost_m) : std::nullopt);
  set_optional(f, "los_certified_share", pilots ? std::optional(s->los_certified_share) : std::nullopt);
  set_optional(f, "max_distance_m", pilots ? std::optional(s->max_distance_m) : std::nullopt);
  set_optional(f, "beyond_vlos_m", pilots ? std::optional(s->beyond_vlos_m) : std::nullopt);
  set_optional(f, "fresnel_share", radios ? std::optional(s->fresnel_share) : std::nullopt);
}

void write_legs(GDALDataset& ds, const std::string& path, const OGRSpatialReference* srs, const GeoFrame& geo,
                const GpkgContent& c) {
  std::vector<FieldSpec> fields = {{"from", OFTInteger},
                                   {"to", OFTInteger},
                                   {"length_m", OFTReal},
                                   {"min_clearance_m", OFTReal},
                                   {"hits_geometry", OFTInteger, OFSTBoolean},
                                   {"unsafe", OFTInteger, OFSTBoolean},
                                   {"los_share", OFTReal}};
  if (c.line_of_sight)
    for (const auto& f : sight_fields()) fields.push_back(f);
  LayerWriter layer(ds, path, "legs", srs, wkbLineString25D, fields);
  std::map<std::pair<std::size_t, std::size_t>, const coverage::LegSight*> los;
  if (c.line_of_sight)
    for (const auto& l : c.line_of_sight->legs) los[{l.from, l.to}] = &l;
  for (const auto& l : c.legs) {
    if (l.from >= c.waypoints.size() || l.to >= c.waypoints.size()) continue;
    auto f = layer.feature();
    f->SetField("from", static_cast<int>(l.from + 1));
    f->SetField("to", static_cast<int>(l.to + 1));
    f->SetField("length_m", l.length_m);
    f->SetField("min_clearance_m", l.min_clearance_m);
    f->SetField("hits_geometry", l.intersects ? 1 : 0);
    f->SetField("unsafe", l.intersects || l.min_clearance_m < c.clearance_m ? 1 : 0);
    const auto it = los.find({l.from, l.to});
    const coverage::LegSight* s = it != los.end() ? it->second : nullptr;
    set_optional(*f, "los_share", s ? std::optional(s->los_share) : std::nullopt);
    if (c.line_of_sight) set_sight_fields(*f, s, c.line_of_sight);
    OGRLineString line;
    for (const std::size_t k : {l.from, l.to}) {
      const OGRPoint p = crs_point(c.waypoints[k].position, geo);
      line.addPoint(&p);
    }
    f->SetGeometry(&line);
    layer.add(*f);
  }
}

// A tour's or trajectory's legs as flown (the path's points of each leg), with their line of
// sight: what the pilot keeps in sight along the curve, not along the chord.
void write_sight_legs(GDALDataset& ds, const std::string& path, const OGRSpatialReference* srs, const GeoFrame& geo,
                      const GpkgContent& c) {
  std::vector<FieldSpec> fields = {{"leg", OFTInteger},
                                   {"uav", OFTInteger},
                                   {"from", OFTInteger},
                                   {"to", OFTInteger},
                                   {"length_m", OFTReal},
                                   {"los_share", OFTReal},
                                   {"lost", OFTInteger, OFSTBoolean}};
  for (const auto& f : sight_fields()) fields.push_back(f);
  LayerWriter layer(ds, path, "sight_legs", srs, wkbLineString25D, fields);
  const coverage::LineOfSight& los = *c.line_of_sight;
  std::size_t offset = 0;
  for (std::size_t u = 0; u < c.flown_paths->size(); ++u) {
    const coverage::FlownPath& fp = (*c.flown_paths)[u];
    std::vector<OGRLineString> lines(fp.leg_ends.size());
    for (std::size_t k = 0; k < fp.segment_leg.size() && k + 1 < fp.points.size(); ++k) {
      OGRLineString& l = lines[fp.segment_leg[k]];
      for (const std::size_t q : {k, k + 1}) {
        const OGRPoint p = crs_point(fp.points[q], geo);
        if (q == k && l.getNumPoints() > 0) continue;  // the previous segment's end
        l.addPoint(&p);
      }
    }
    for (std::size_t l = 0; l < fp.leg_ends.size() && offset + l < los.legs.size(); ++l) {
      const coverage::LegSight& s = los.legs[offset + l];
      auto f = layer.feature();
      f->SetField("leg", static_cast<int>(offset + l + 1));
      f->SetField("uav", static_cast<int>(u + 1));
      f->SetField("from", static_cast<int>(s.from + 1));
      f->SetField("to", static_cast<int>(s.to + 1));
      f->SetField("length_m", s.length_m);
      f->SetField("los_share", s.los_share);
      f->SetField("lost", s.lost.empty() ? 0 : 1);
      set_sight_fields(*f, &s, &los);
      f->SetGeometry(&lines[l]);
      layer.add(*f);
    }
    offset += fp.leg_ends.size();
  }
}

// The pilots and the radio antennas where line of sight was measured from.
void write_observers(GDALDataset& ds, const std::string& path, const OGRSpatialReference* srs, const GeoFrame& geo,
                     const coverage::LineOfSight& los) {
  LayerWriter layer(ds, path, "observers", srs, wkbPoint25D,
                    {{"label", OFTString}, {"role", OFTString}, {"height_m", OFTReal}, {"source", OFTString}});
  auto add = [&](const coverage::Observer& o, const char* role) {
    auto f = layer.feature();
    f->SetField("label", o.label.c_str());
    f->SetField("role", role);
    f->SetField("height_m", o.height_m);
    f->SetField("source", o.source.c_str());
    OGRPoint p = crs_point(o.position, geo);
    f->SetGeometry(&p);
    layer.add(*f);
  };
  for (const auto& o : los.pilots) add(o, "pilot");
  for (const auto& o : los.radios) add(o, "antenna");
}

// The footprints in the CRS, each clipped by the area (an empty geometry when nothing is left).
std::vector<std::unique_ptr<OGRGeometry>> footprints(const GpkgContent& c, const GeoFrame& geo, std::vector<double>& ground_z) {
  const io::SurfaceQuery ground = c.site->surface_query();
  const OGRMultiPolygon area = crs_area(c.site->area, geo);
  std::vector<std::unique_ptr<OGRGeometry>> out;
  ground_z.assign(c.cameras.size(), NAN);
  // Over a gap in the surface (a tile's terrain that stops short of its bounding box) the camera
  // still sees the ground around it: its footprint is taken on the target's lowest sample.
  double lowest = NAN;
  if (c.target)
    for (const double z : c.target->z) lowest = std::isnan(lowest) ? z : std::min(lowest, z);
  for (std::size_t k = 0; k < c.cameras.size(); ++k) {
    const Vec3& p = c.cameras[k];
    const auto z = ground(p.x(), p.y());
    ground_z[k] = z ? *z : lowest;
    std::vector<Vec2> ring;
    if (std::isfinite(ground_z[k])) ring = camera_footprint(*c.visibility, p, attitude_of(c, k), ground_z[k]);
    if (ring.size() < 3) {
      out.push_back(nullptr);
      continue;
    }
    OGRPolygon poly;
    OGRLinearRing r = crs_ring(ring, geo);
    poly.addRing(&r);
    std::unique_ptr<OGRGeometry> clipped(poly.Intersection(&area));
    if (clipped && clipped->IsEmpty()) clipped.reset();
    if (clipped && wkbFlatten(clipped->getGeometryType()) != wkbMultiPolygon) {
      // GEOS returns a Polygon, or a collection when the clip leaves edges: keep the areas.
      auto mp = std::make_unique<OGRMultiPolygon>();
      if (wkbFlatten(clipped->getGeometryType()) == wkbPolygon) mp->addGeometry(clipped.get());
      else if (const auto* gc = dynamic_cast<const OGRGeometryCollection*>(clipped.get()))
        for (const auto* g : *gc)
          if (wkbFlatten(g->getGeometryType()) == wkbPolygon) mp->addGeometry(g);
      clipped = mp->IsEmpty() ? nullptr : std::move(mp);
    }
    out.push_back(std::move(clipped));
  }
  return out;
}

void write_footprints(GDALDataset& ds, const std::string& path, const OGRSpatialReference* srs, const GpkgContent& c,
                      const std::vector<std::unique_ptr<OGRGeometry>>& shapes, const std::vector<double>& ground_z) {
  LayerWriter layer(ds, path, "footprints", srs, wkbMultiPolygon,
                    {{"camera", OFTInteger},
                     {"seen_m2", OFTReal},
                     {"unique_m2", OFTReal},
                     {"ground_z_m", OFTReal},
                     {"yaw_deg", OFTReal},
                     {"pitch_deg", OFTReal},
                     {"roll_deg", OFTReal}});
  const bool areas = c.result && c.result->camera_seen_area_m2.size() == c.cameras.size();
  for (std::size_t k = 0; k < c.cameras.size(); ++k) {
    auto f = layer.feature();
    f->SetField("camera", static_cast<int>(k + 1));
    set_optional(*f, "seen_m2", areas ? std::optional(c.result->camera_seen_area_m2[k]) : std::nullopt);
    set_optional(*f, "unique_m2", areas ? std::optional(c.result->camera_unique_area_m2[k]) : std::nullopt);
    // The ground in the CRS's heights, like the geometries' z.
    set_optional(*f, "ground_z_m",
                 std::isfinite(ground_z[k]) ? std::optional(ground_z[k] + c.site->georef->origin().z()) : std::nullopt);
    const camera::Attitude a = attitude_of(c, k);
    f->SetField("yaw_deg", a.yaw_deg), f->SetField("pitch_deg", a.pitch_deg), f->SetField("roll_deg", a.roll_deg);
    if (shapes[k]) f->SetGeometry(shapes[k].get());
    layer.add(*f);
  }
}

// Holes: find_holes' regions polygonized as holes.geojson has them, with the waypoint nearest to
// each and whether any footprint reaches it.
void write_holes(GDALDataset& ds, const std::string& path, const OGRSpatialReference* srs, const GeoFrame& geo,
                 const GpkgContent& c, const std::vector<std::unique_ptr<OGRGeometry>>& shapes) {
  const detail::HolePolygons polygons = detail::hole_polygons(*c.target, c.result->count, geo);
  LayerWriter layer(ds, path, "holes", srs, wkbPolygon,
                    {{"rank", OFTInteger},
                     {"area_m2", OFTReal},
                     {"cells", OFTInteger64},
                     {"class", OFTString},
                     {"nearest_waypoint", OFTInteger},
                     {"nearest_distance_m", OFTReal}});
  std::vector<Vec3> positions;
  for (const auto& w : c.waypoints) positions.push_back(w.position);
  polygons.layer->ResetReading();
  while (OGRFeature* src = polygons.layer->GetNextFeature()) {
    std::unique_ptr<OGRFeature> owned(src);
    const int rank = src->GetFieldAsInteger(0);
    if (rank < 1 || static_cast<std::size_t>(rank) > polygons.holes.size()) continue;
    const coverage::Hole& h = polygons.holes[static_cast<std::size_t>(rank - 1)];
    auto f = layer.feature();
    f->SetField("rank", rank);
    f->SetField("area_m2", h.area_m2);
    f->SetField("cells", static_cast<GIntBig>(h.cells));
    const OGRPoint centroid(h.centroid.x() + geo.offset.x(), h.centroid.y() + geo.offset.y());
    const bool in_view = std::any_of(shapes.begin(), shapes.end(), [&](const auto& s) { return s && s->Contains(&centroid); });
    f->SetField("class", in_view ? "hidden" : "out_of_view");
    if (const auto near = coverage::nearest_in_xy(positions, h.centroid)) {
      f->SetField("nearest_waypoint", static_cast<int>(near->index + 1));
      f->SetField("nearest_distance_m", near->distance_m);
    } else {
      f->SetFieldNull(f->GetFieldIndex("nearest_waypoint"));
      f->SetFieldNull(f->GetFieldIndex("nearest_distance_m"));
    }
    f->SetGeometry(src->GetGeometryRef());
    layer.add(*f);
  }
}

void write_paths(GDALDataset& ds, const std::string& path, const OGRSpatialReference* srs, const GeoFrame& geo,
                 const GpkgContent& c) {
  LayerWriter layer(ds, path, "path", srs, wkbLineStringZM,
                    {{"uav", OFTInteger}, {"length_m", OFTReal}, {"duration_s", OFTReal}, {"max_speed_mps", OFTReal}});
  for (const auto& p : c.paths) {
    auto f = layer.feature();
    f->SetField("uav", static_cast<int>(p.uav));
    f->SetField("length_m", p.length_m);
    f->SetField("duration_s", p.t_s.empty() ? 0.0 : p.t_s.back());
    set_optional(*f, "max_speed_mps", p.max_speed_mps);
    OGRLineString line;
    for (std::size_t k = 0; k < p.points.size(); ++k) {
      const Vec3 q = p.points[k] + geo.offset;
      line.addPoint(q.x(), q.y(), q.z(), k < p.t_s.size() ? p.t_s[k] : 0.0);
    }
    f->SetGeometry(&line);
    layer.add(*f);
  }
}

void write_photos(GDALDataset& ds, const std::string& path, const OGRSpatialReference* srs, const GeoFrame& geo,
                  const GpkgContent& c) {
  LayerWriter layer(ds, path, "photos", srs, wkbPoint25D,
                    {{"camera", OFTInteger},
                     {"file", OFTString},
                     {"time", OFTString},
                     {"source", OFTString},
                     {"seen_m2", OFTReal},
                     {"unique_m2", OFTReal},
                     {"yaw_deg", OFTReal},
                     {"pitch_deg", OFTReal},
                     {"roll_deg", OFTReal}});
  const auto& used = c.photos->used;
  const bool areas = c.result && c.result->camera_seen_area_m2.size() == used.size();
  for (std::size_t k = 0; k < used.size(); ++k) {
    auto f = layer.feature();
    f->SetField("camera", static_cast<int>(k + 1));
    f->SetField("file", used[k].file.c_str());
    f->SetField("time", used[k].time.c_str());
    f->SetField("source", used[k].source.c_str());
    set_optional(*f, "seen_m2", areas ? std::optional(c.result->camera_seen_area_m2[k]) : std::nullopt);
    set_optional(*f, "unique_m2", areas ? std::optional(c.result->camera_unique_area_m2[k]) : std::nullopt);
    const Waypoint& w = used[k].pose;
    set_optional(*f, "yaw_deg", w.yaw_deg), set_optional(*f, "pitch_deg", w.pitch_deg), set_optional(*f, "roll_deg", w.roll_deg);
    OGRPoint p = crs_point(w.position, geo);
    f->SetGeometry(&p);
    layer.add(*f);
  }
}

}  // namespace

std::vector<Vec2> camera_footprint(const coverage::VisibilityOptions& vis, const Vec3& position, const camera::Attitude& att,
                                   double ground_z) {
  std::vector<Vec2> ring;
  if (!(position.z() > ground_z)) return ring;
  if (vis.frustum) {
    const auto corners = vis.frustum->footprint_on_plane(camera::axes_of({position, att}), ground_z);
    if (!corners) return ring;
    for (const auto& q : *corners) ring.push_back(q.head<2>());
    if (geometry::signed_area(ring) < 0) std::reverse(ring.begin(), ring.end());
    return ring;
  }
  const double r = vis.cone.footprint_radius(position.z() - ground_z);
  for (int k = 0; k < kConeSides; ++k) {
    const double a = 2.0 * M_PI * k / kConeSides;
    ring.push_back(position.head<2>() + r * Vec2(std::cos(a), std::sin(a)));
  }
  return ring;
}

std::vector<scene::LegClearance> plan_legs(const site::Site& site, const std::vector<Vec3>& waypoints, double resolution_m,
                                           double clearance_m, bool closed) {
  return scene::leg_clearances(site.scene, waypoints, closed, std::clamp(resolution_m / 2, 0.5, 10.0),
                               std::max(500.0, 10.0 * clearance_m));
}

void write_coverage_gpkg(const std::string& path, const GpkgContent& c) {
  if (!c.site || !c.site->georef || !c.visibility)
    throw Error(ErrorCategory::kUsage, path + ": a GeoPackage needs a georeferenced site and a camera");
  GDALAllRegister();
  const GeoFrame geo = geo_frame(*c.site);
  const auto srs = detail::spatial_ref(geo, path);
  const OGRSpatialReference* sr = srs ? &*srs : nullptr;
  if (!OGRGeometryFactory::haveGEOS())
    throw Error(ErrorCategory::kInternal, "GDAL was built without GEOS: cannot clip footprints");
  io::write_path_atomically(path, [&](const std::string& tmp) {
    GDALDriver* drv = GetGDALDriverManager()->GetDriverByName("GPKG");
    if (!drv) throw Error(ErrorCategory::kInternal, "GDAL has no GPKG driver");
    std::unique_ptr<GDALDataset> ds(drv->Create(tmp.c_str(), 0, 0, 0, GDT_Unknown, nullptr));
    if (!ds) throw_io_error(path, "cannot create GeoPackage: " + std::string(CPLGetLastErrorMsg()));
    // One transaction: a GeoPackage commits every feature on its own otherwise (a sync each).
    if (ds->StartTransaction() != OGRERR_NONE) throw_io_error(path, "cannot start a GeoPackage transaction");
    std::vector<std::string> layers = {"waypoints"};
    write_waypoints(*ds, path, sr, geo, c);
    if (c.legs_layer) write_legs(*ds, path, sr, geo, c), layers.push_back("legs");
    std::vector<double> ground_z;
    const auto shapes = footprints(c, geo, ground_z);
    if (c.target && c.target->is_raster() && c.result && c.result->count.size() == c.target->size())
      write_holes(*ds, path, sr, geo, c, shapes), layers.push_back("holes");
    if (!c.cameras.empty()) write_footprints(*ds, path, sr, c, shapes, ground_z), layers.push_back("footprints");
    if (!c.paths.empty()) write_paths(*ds, path, sr, geo, c), layers.push_back("path");
    if (c.photos && !c.photos->used.empty()) write_photos(*ds, path, sr, geo, c), layers.push_back("photos");
    if (c.line_of_sight && c.flown_paths) write_sight_legs(*ds, path, sr, geo, c), layers.push_back("sight_legs");
    if (c.line_of_sight) write_observers(*ds, path, sr, geo, *c.line_of_sight), layers.push_back("observers");
    write_layer_styles(*ds, path, layers);
    if (ds->CommitTransaction() != OGRERR_NONE)
      throw_io_error(path, "cannot commit the GeoPackage: " + std::string(CPLGetLastErrorMsg()));
    CPLErrorReset();
    ds.reset();
    if (CPLGetLastErrorType() == CE_Failure)
      throw_io_error(path, "cannot finish the GeoPackage: " + std::string(CPLGetLastErrorMsg()));
  });
}

GpkgContent flight_gpkg(const site::Site& site, const coverage::VisibilityOptions& vis, const std::vector<Vec3>& waypoints) {
  GpkgContent c;
  c.site = &site;
  c.visibility = &vis;
  c.waypoints = site::waypoints_at(waypoints);
  c.visit.assign(waypoints.size(), 0);
  c.uav.assign(waypoints.size(), 0);
  return c;
}

void add_visits(GpkgContent& c, const std::vector<std::size_t>& order, std::size_t uav) {
  for (std::size_t k = 0; k < order.size(); ++k)
    if (order[k] < c.visit.size() && c.visit[order[k]] == 0) c.visit[order[k]] = k + 1, c.uav[order[k]] = uav;
}

void set_audit(GpkgContent& c, const coverage::Audit& a, const coverage::Target* target) {
  c.cameras = a.cameras;
  c.attitudes.clear();
  for (const auto& p : a.poses) c.attitudes.push_back(p.attitude);
  c.result = &a.result;
  c.target = target;
}

void write_route_gpkg(io::StagedDirectory& out, const site::Site& site, const coverage::VisibilityOptions& vis,
                      const coverage::Target& target, const coverage::CoverageResult& result, std::vector<Waypoint> route) {
  if (!site.georef) return;
  GpkgContent c;
  c.site = &site;
  c.visibility = &vis;
  c.waypoints = std::move(route);
  for (const auto& w : c.waypoints) c.cameras.push_back(w.position);
  for (const auto& p : camera::resolve_attitudes(c.waypoints, {})) c.attitudes.push_back(p.attitude);
  c.result = &result;
  c.target = &target;
  c.cameras_are_waypoints = true;
  c.legs_layer = true;
  c.clearance_m = coverage::AuditSettings{}.clearance_m;
  c.legs = plan_legs(site, c.cameras, target.resolution_m, c.clearance_m);
  write_coverage_gpkg(out.path("coverage.gpkg"), c);
}

void write_coverage_gpkg_if_georeferenced(io::StagedDirectory& out, const GpkgContent& c) {
  if (c.site && c.site->georef) write_coverage_gpkg(out.path("coverage.gpkg"), c);
}

}  // namespace vantage::report
