// Temporary timing experiment (removed before hand-off).
#include <gtest/gtest.h>
#include <chrono>
#include <cstdio>
#include "vantage/coverage/sampling.hpp"
#include "vantage/coverage/visibility.hpp"
#include "vantage/io/mesh.hpp"
#include "vantage/core/parallel.hpp"
using namespace vantage;
TEST(OptimizeExperiment, Timing) {
  for (const char* name : {"city_small", "mountains_small"}) {
  auto r = io::load_mesh(std::string(VANTAGE_SOURCE_DIR) + "/meshes/" + name + ".obj");
  scene::Scene sc; sc.add_mesh(std::move(r.mesh)); sc.commit();
  coverage::SamplingOptions so;
  auto t0 = std::chrono::steady_clock::now();
  auto target = coverage::build_raster_target(sc, so);
  auto sec = [](auto a){ return std::chrono::duration<double>(std::chrono::steady_clock::now()-a).count(); };
  std::printf("%s target %zu samples res %.2f built %.3f s\n", name, target.size(), target.resolution_m, sec(t0));
  coverage::VisibilityOptions vo; coverage::VisibilityKernel k(sc, target, vo);
  const Aabb3 b = sc.bounds();
  double sx = b.size().x(), sy = b.size().y();
  for (double h : {40.0, 60.0, 120.0}) {
    std::vector<Vec3> cams;
    for (int j = 0; j < 10; ++j) for (int i = 0; i < 10; ++i) {
      double x = b.min.x() + (i + 0.5) * sx / 10, y = b.min.y() + (j + 0.5) * sy / 10;
      auto top = sc.top_surface(x, y);
      double zs = top ? top->position.z() : 0;
      cams.push_back(Vec3(x, y, zs + h * (name[0]=='m' ? 5 : 1)));
    }
    ThreadLimit tl(1);
    t0 = std::chrono::steady_clock::now();
    auto res = k.accumulate(cams);
    double ta = sec(t0);
    t0 = std::chrono::steady_clock::now();
    std::vector<std::uint32_t> out; std::uint64_t rays = 0;
    for (auto& c : cams) { out.clear(); rays += k.visible_samples(c, out); }
    double tv = sec(t0);
    std::uint64_t cov = 0; for (auto c : res.count) cov += c > 0;
    std::printf("  h %.0f: accumulate %.3f s (%llu rays), 100 visible_samples %.3f s, coverage %.3f\n", h, ta,
                (unsigned long long)res.rays_cast, tv, double(cov) / target.size());
  }
  }
}
