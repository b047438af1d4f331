#pragma once
// Option groups shared by the subcommands that load a scene and trace cameras.
#include <CLI/CLI.hpp>

#include <optional>
#include <string>
#include <vector>

#include "vantage/coverage/sampling.hpp"
#include "vantage/coverage/visibility.hpp"
#include "vantage/io/dem.hpp"
#include "vantage/io/georeference.hpp"
#include "vantage/scene/scene.hpp"

namespace vantage::cli {

struct SceneInputs {
  std::vector<std::string> meshes;
  std::string dem;
  std::string up = "z";
  double scale = 1.0;
};

struct SceneLoad {
  scene::Scene scene;
  std::optional<io::Dem> dem;  ///< the DEM's metadata (its heights moved into the scene)
  std::string crs_wkt;         ///< CRS of the inputs, when known
  std::size_t triangles = 0;
  std::size_t degenerate_dropped = 0;
  std::vector<std::string> inputs;
};

struct CameraInputs {
  double fov_deg = 90.0;
  std::optional<double> max_range_m;  // unset = no limit
  std::optional<double> max_gsd_cm;
  double max_incidence_deg = 90.0;
  double pixel_pitch_um = 2.41;
  double focal_mm = 8.8;
};

struct TargetInputs {
  std::string area;
  std::string area_crs;  // --area-crs: the CRS of --area's coordinates ("local" = the input's)
  std::optional<double> resolution_m;  // unset = default_resolution()
};

void add_scene_options(CLI::App* app, SceneInputs& in);
void add_camera_options(CLI::App* app, CameraInputs& in);
void add_target_options(CLI::App* app, TargetInputs& in);

/// Loads and commits every --mesh; prints what was loaded when `verbose`.
SceneLoad load_scene(const SceneInputs& in, bool verbose);
coverage::VisibilityOptions visibility_options(const CameraInputs& in);
/// With a DEM and no --resolution, the samples are the DEM's own cell centres.
/// `georef` (may be null) converts an --area given in lat/lon or another CRS; `verbose` prints
/// which frame the area was read in when it was converted.
coverage::SamplingOptions sampling_options(const TargetInputs& in, const SceneLoad& scene, const io::Georeference* georef,
                                           bool verbose);
/// A short name of the inputs for titles ("city.obj", "rainier.tif + city.obj").
std::string inputs_title(const SceneInputs& in);
/// A coverage fraction as "97.6 %" for titles; never rounds a shortfall up to "100.0 %".
std::string percent_text(double fraction);

/// True when stderr is a terminal (progress lines go there only then).
bool stderr_is_terminal();

}  // namespace vantage::cli
