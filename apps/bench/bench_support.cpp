#include "bench_support.hpp"

#include <malloc.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <string>

#include "vantage/coverage/sampling.hpp"

namespace vantage::bench {

double cpu_seconds() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

double median(std::vector<double> values) {
  std::sort(values.begin(), values.end());
  const std::size_t n = values.size();
  return n % 2 ? values[n / 2] : 0.5 * (values[n / 2 - 1] + values[n / 2]);
}

void reset_peak_rss() {
  malloc_trim(0);
  reset_peak_resident_memory();
}

ChildRun run_command(const std::string& cmd) {
  const auto t0 = Clock::now();
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::execl("/bin/sh", "sh", "-c", cmd.c_str(), static_cast<char*>(nullptr));
    ::_exit(127);
  }
  int status = 0;
  rusage ru{};
  ::wait4(pid, &status, 0, &ru);
  ChildRun r;
  r.seconds = seconds_since(t0);
  r.peak_mb = static_cast<double>(ru.ru_maxrss) / 1024.0;
  r.ok = WIFEXITED(status) && WEXITSTATUS(status) == 0;
  return r;
}

std::string self_path() { return std::filesystem::read_symlink("/proc/self/exe").string(); }

scene::Scene mesh_scene(geometry::TriangleMesh mesh) {
  scene::Scene scene;
  scene.add_mesh(std::move(mesh));
  scene.commit();
  return scene;
}

coverage::Target raster_target(const scene::Scene& scene, double resolution_m) {
  coverage::SamplingOptions so;
  so.resolution_m = resolution_m;
  return coverage::build_raster_target(scene, so);
}

std::vector<Vec2> lattice_xy(const Aabb3& box, int side) {
  std::vector<Vec2> xy;
  xy.reserve(static_cast<std::size_t>(side) * static_cast<std::size_t>(side));
  for (int j = 0; j < side; ++j)
    for (int i = 0; i < side; ++i)
      xy.emplace_back(box.min.x() + (i + 0.5) * box.size().x() / side, box.min.y() + (j + 0.5) * box.size().y() / side);
  return xy;
}

void print_json_line(const nlohmann::ordered_json& result) {
  std::printf("%s\n", result.dump().c_str());
  std::fflush(stdout);
}

}  // namespace vantage::bench
