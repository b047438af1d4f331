#pragma once
/// view3d.html: a 3D view of an audit people can turn in the browser (WebGL through three.js,
/// inlined; no network). The surface coloured by the heatmap legend's scale (multiplicity, best
/// GSD, and when the audit has them revisit and reconstructability: a switch), the cameras as small frusta or cones, the path,
/// the waypoint numbers, the holes outlined and the observers. The scene travels as one compact binary buffer (quantised
/// positions, triangle indices, per-face values), decimated to a stated budget.
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "vantage/camera/frustum.hpp"
#include "vantage/coverage/audit.hpp"
#include "vantage/coverage/reconstruction.hpp"
#include "vantage/coverage/result.hpp"
#include "vantage/coverage/revisit.hpp"
#include "vantage/coverage/surface_metrics.hpp"
#include "vantage/coverage/target.hpp"
#include "vantage/coverage/visibility.hpp"
#include "vantage/geometry/triangle_mesh.hpp"
#include "vantage/site/site.hpp"

namespace vantage::report {

/// The budget of the page: at most this many triangles (WebGL keeps a few hundred bytes of GPU
/// and JS memory per drawn triangle; 2 M is what a laptop browser turns smoothly) ...
inline constexpr std::size_t kView3dMaxTriangles = 2'000'000;
/// ... and at most this many bytes of page (the scene buffer's base64 and three.js).
inline constexpr std::size_t kView3dMaxPageBytes = 60'000'000;
/// Where Debian's libjs-three installs three.js (scripts/install-deps.sh installs it).
inline constexpr const char* kThreeJsDir = "/usr/share/javascript/three";

/// The drawn surface: triangles in the local frame, one value per face.
struct View3dSurface {
  /// A face outside the target (a facade of a raster audit, …): drawn in a neutral grey.
  static constexpr std::uint16_t kNeutral = 0xFFFF;
  geometry::TriangleMesh mesh;
  std::vector<std::uint16_t> count;  ///< per face: cameras seeing it (0 = never seen, capped at 65534) or kNeutral
  std::vector<float> gsd_cm;         ///< per face: best GSD, cm (infinity: never seen, no optics, neutral)
  /// Per face, empty when the audit has none (View3dLayers): revisit.png's bin (0 = not seen),
  /// and reconstructability q (NaN = fewer than 2 views within d_max). A face (or merged cell)
  /// shows the worst of its seen samples, a missing value winning, as a merged cell's count.
  std::vector<std::uint16_t> revisit_bin;
  std::vector<float> recon_q;
  std::size_t source_triangles = 0;  ///< faces before decimation
  std::string decimation;            ///< what was done to meet the budget, for the page ("" = nothing)
};

/// A mesh decimated by vertex clustering: vertices snapped to the mean of their cell of a cubic
/// grid, faces that collapse dropped. source_face[k] is the input face output face k came from.
struct DecimatedMesh {
  geometry::TriangleMesh mesh;
  std::vector<std::size_t> source_face;
  double cell_m = 0.0;  ///< the grid's cell (0: the input was within budget, returned unchanged)
};

/// Clusters `mesh` on grids growing by 25 % until at most `max_triangles` faces remain.
/// Deterministic. O(faces) per try, a handful of tries.
DecimatedMesh decimate_to_budget(const geometry::TriangleMesh& mesh, std::size_t max_triangles);

/// Per-sample quantities for the colour switch beyond count and GSD (each empty: not measured).
struct View3dLayers {
  std::vector<std::uint32_t> revisit_bin;  ///< per sample: revisit.png's bin (report::revisit_bin; 0 = never seen)
  std::vector<float> recon_q;              ///< per sample: q (report::reconstructability_values; NaN = under 2 views)
};

/// The surface of a raster or surface target. A surface target: the site's mesh, each face
/// coloured from its samples (the median count of a face seen at all, at least 1). A raster
/// target: the top surface from its cells (merged k × k, the least count kept so that a hole
/// never disappears, when the cells exceed the budget), and the mesh's faces that do not face
/// up drawn neutral (the facades). O(samples + faces).
View3dSurface view3d_surface(const site::Site& site, const coverage::Target& target, const coverage::CoverageResult& result,
                             const coverage::SurfaceMetrics* surface, std::size_t max_triangles = kView3dMaxTriangles,
                             const View3dLayers* layers = nullptr);

/// The surface as the page's binary buffer, little-endian, sections 4-byte aligned:
/// uint16 x, y, z per vertex (position = origin + q · step, per axis; step 0 on a flat axis), then uint32 a, b, c per
/// face, then uint16 count per face, then uint16 best GSD per face in mm (0xFFFF: none); then, only
/// when the surface has them (the page's budget stays the same without), uint16 revisit bin per
/// face (0 = not seen, 1 … as revisit.png; 0xFFFF: neutral) and uint16 q per face in units of
/// `recon_unit` (q = value · recon_unit; 0xFFFF: fewer than 2 views or neutral).
struct View3dBuffer {
  std::string bytes;
  Vec3 origin = Vec3::Zero(), step = Vec3::Ones();
  std::size_t vertices = 0, faces = 0;
  std::size_t index_offset = 0, count_offset = 0, gsd_offset = 0;  ///< byte offsets of the sections
  bool has_revisit = false, has_recon = false;
  std::size_t revisit_offset = 0, recon_offset = 0;  ///< byte offsets of the optional sections
  double recon_unit = 0.0;                           ///< q per step of the recon section
};
View3dBuffer encode_view3d_surface(const View3dSurface& surface);

/// A camera of the view.
struct View3dCamera {
  Vec3 position = Vec3::Zero();
  camera::Attitude attitude;
  std::string source;  ///< what placed it ("waypoint", "photo", …)
};

/// Everything the page shows.
struct View3dInput {
  const site::Site* site = nullptr;
  const coverage::Target* target = nullptr;
  const coverage::CoverageResult* result = nullptr;
  const coverage::SurfaceMetrics* surface = nullptr;  ///< a surface target's face metrics
  const coverage::VisibilityOptions* visibility = nullptr;
  /// A fleet's revisit analysis over `target` (plan tour / trajectory with --horizon, --uavs …) and
  /// `audit --reconstructability`'s per-sample values: the colour switch's revisit and
  /// reconstructability modes, on revisit.png's bins and reconstructability.png's scale.
  const coverage::RevisitResult* revisit = nullptr;
  const coverage::SampleReconstruction* recon_samples = nullptr;
  const coverage::Reconstruction* reconstruction = nullptr;
  std::vector<View3dCamera> cameras;     ///< in the result's camera order
  std::vector<Vec3> waypoints;           ///< numbered 1 …
  std::vector<std::vector<Vec3>> paths;  ///< flight paths (a tour's flown path, the waypoint legs …)
  /// Per path, the aircraft flying it (1 …), for a fleet's own colours; empty: one aircraft.
  std::vector<std::size_t> path_aircraft;
  std::vector<std::pair<Vec3, std::string>> observers;  ///< pilots and antennas
  std::vector<std::pair<Vec3, Vec3>> sight_lost;        ///< stretches of the path out of every observer's sight
  std::string title;
  /// How `target`'s cells were merged before the page saw them (a tiled audit's), said on the page.
  std::string merged;
  std::size_t merged_from_cells = 0;  ///< with `merged`: the target's cells before (the page's "decimated from")
  /// With `merged`: the whole raster's area seen exactly k times (CoverageMetrics), for the
  /// legend's shares and top bin, as coverage.png states them (not the merged cells' least counts).
  const std::vector<double>* count_area_m2 = nullptr;
  std::size_t max_triangles = kView3dMaxTriangles;
  std::string three_js_dir = kThreeJsDir;
};

/// The cameras of an audit: its traced positions with their poses' attitudes, each placed by `source`.
std::vector<View3dCamera> view3d_cameras(const coverage::Audit& audit, const std::string& source);
/// Cameras at `positions` looking straight down (a waypoint plan's), placed by `source`.
std::vector<View3dCamera> view3d_cameras(const std::vector<Vec3>& positions, const std::string& source);

/// True when three.js is installed in `three_js_dir` (write_view3d_html then writes a page).
bool view3d_available(const std::string& three_js_dir = kThreeJsDir);

/// Writes view3d.html to `path` atomically. Returns "" when written, else why it was not (three.js
/// is not installed: no page rather than a broken one). Throws kIo when `path` cannot be written.
std::string write_view3d_html(const std::string& path, const View3dInput& input);

}  // namespace vantage::report
