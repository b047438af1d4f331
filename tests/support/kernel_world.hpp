#pragma once
// A scene, its raster target and a cone-camera visibility kernel over it, for the optimize
// tests; heap-held because the kernel keeps references to the scene and target.
#include <memory>

#include "vantage/coverage/sampling.hpp"
#include "vantage/coverage/visibility.hpp"
#include "vantage/scene/scene.hpp"

namespace vantage::testing {

struct KernelWorld {
  scene::Scene scene;
  coverage::Target target;
  std::unique_ptr<coverage::VisibilityKernel> kernel;
};

inline std::unique_ptr<KernelWorld> make_kernel_world(geometry::TriangleMesh mesh, double resolution_m, double fov_deg = 90.0) {
  auto w = std::make_unique<KernelWorld>();
  w->scene.add_mesh(std::move(mesh));
  w->scene.commit();
  coverage::SamplingOptions so;
  so.resolution_m = resolution_m;
  w->target = coverage::build_raster_target(w->scene, so);
  coverage::VisibilityOptions vo;
  vo.cone.fov_deg = fov_deg;
  w->kernel = std::make_unique<coverage::VisibilityKernel>(w->scene, w->target, vo);
  return w;
}

}  // namespace vantage::testing
