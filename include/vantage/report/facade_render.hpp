#pragma once
/// facades.png: an oblique shaded render of a surface target's mesh, each triangle coloured by
/// how many cameras see it (coverage.ply's palette), with the camera positions drawn — the view
/// a top-down heatmap cannot give of walls.
#include <cstdint>
#include <string>
#include <vector>

#include "vantage/camera/frustum.hpp"
#include "vantage/coverage/result.hpp"
#include "vantage/coverage/target.hpp"
#include "vantage/geometry/triangle_mesh.hpp"
#include "vantage/scene/scene.hpp"

namespace vantage::report {

struct FacadeRenderInput {
  const scene::Scene* scene = nullptr;
  /// Per scene mesh geometry: its first triangle in the per-face arrays (site::Site::mesh_first_face);
  /// hits on other geometry (a DEM) are drawn grey.
  const std::vector<std::uint32_t>* mesh_first_face = nullptr;
  const geometry::TriangleMesh* mesh = nullptr;                      ///< the sampled mesh (site::Site::mesh)
  const coverage::Target* target = nullptr;                          ///< its surface target
  const coverage::PerSample<std::uint32_t>* sample_count = nullptr;  ///< per target sample: cameras seeing it
  std::vector<camera::Pose> cameras;                                 ///< drawn as dots with a view tick
  std::string title;
  int panel_width_px = 900, panel_height_px = 760;  ///< each of the two views
  double elevation_deg = 35.0;                      ///< the views look down at this angle
};

/// Renders two orthographic views (from the south-west and from the north-east) side by side by
/// one Embree primary ray per pixel, Lambert-shaded, with a legend; each pixel takes the colour
/// of the target sample whose stratum it hits, so shadows on a large triangle show. O(pixels · log triangles),
/// parallel. Atomic; throws kIo when the file cannot be written.
void write_facades_png(const std::string& path, const FacadeRenderInput& input);

}  // namespace vantage::report
