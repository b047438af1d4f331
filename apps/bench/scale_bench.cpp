// vantage bench --scale: a city-scale audit as a user runs it — a procedural city of 10 M
// triangles over 4 km², a 0.25 m target (64 M samples), 2 000 cameras — through the real CLI, on
// 1 and 2 MPI ranks and 1 and 2 threads, each run a child process (time, peak memory of its
// largest process), checking that every run writes the same coverage.json; then the per-tile
// overhead and a model of N nodes from the measured costs.
#include <fmt/core.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>
#include <vector>

#include "bench.hpp"
#include "bench_support.hpp"
#include "vantage/geometry/procedural.hpp"
#include "vantage/io/obj_writer.hpp"

namespace vantage::bench {

namespace {

struct AuditRun {
  double seconds = 0, peak_mb = 0;
  nlohmann::json coverage;           // the run's coverage.json
  int tiles = 0, rows_per_tile = 0;  // from its target line
};

// Runs `cmd` through sh; wall time and the largest resident size among its processes (wait4's
// rusage covers every descendant waited for: mpirun's ranks included).
AuditRun run_child(const std::string& cmd, const std::string& out_dir) {
  const ChildRun child = run_command(cmd);
  if (!child.ok) throw std::runtime_error("bench --scale: this run failed: " + cmd);
  AuditRun r;
  r.seconds = child.seconds, r.peak_mb = child.peak_mb;
  r.coverage = nlohmann::json::parse(std::ifstream(out_dir + "/coverage.json"));
  std::ifstream log(out_dir + ".log");
  for (std::string line; std::getline(log, line);)
    if (const auto at = line.find("traced in "); at != std::string::npos)
      std::sscanf(line.c_str() + at, "traced in %d tiles of %d rows", &r.tiles, &r.rows_per_tile);
  return r;
}

nlohmann::json result_keys(nlohmann::json j) {
  for (const char* k : {"seconds", "trace_seconds", "threads"}) j.erase(k);
  return j;
}

// The city in blocks of at most 2 M triangles (make_city's range), side by side.
void write_city(const ScaleBenchOptions& o, const std::string& path) {
  const int bx = 2, by = std::max(1, static_cast<int>(std::ceil(o.triangles / 2e6 / bx)));
  geometry::TriangleMesh city;
  for (int j = 0; j < by; ++j)
    for (int i = 0; i < bx; ++i) {
      geometry::CityParams p;
      p.seed = static_cast<std::uint64_t>(1 + i + bx * j);
      p.size_x_m = o.size_m / bx, p.size_y_m = o.size_m / by;
      p.triangles = o.triangles / static_cast<std::size_t>(bx * by);
      geometry::TriangleMesh block = geometry::make_city(p);
      block.translate(Vec3(i * p.size_x_m, j * p.size_y_m, 0.0));
      city.append(block);
    }
  io::write_obj(path, city, "vantage bench --scale city");
}

// A square lattice of cameras 120 m up (cone 60°: a footprint of about 70 m radius over the ground).
void write_plan(const ScaleBenchOptions& o, const std::string& path) {
  std::ofstream out(path);
  out << "x,y,z\n";
  const int side = std::max(1, static_cast<int>(std::lround(std::sqrt(o.cameras))));
  for (int j = 0; j < side; ++j)
    for (int i = 0; i < side; ++i)
      out << fmt::format("{:.2f},{:.2f},120\n", (i + 0.5) * o.size_m / side, (j + 0.5) * o.size_m / side);
}

}  // namespace

void run_scale_bench(const ScaleBenchOptions& o) {
  const std::string dir = (std::filesystem::temp_directory_path() / fmt::format("vantage-scale-{}", ::getpid())).string();
  std::filesystem::create_directories(dir);
  const std::string mesh = dir + "/city.obj", plan = dir + "/plan.csv";
  write_city(o, mesh);
  write_plan(o, plan);
  const std::string audit =
      fmt::format("{} audit --mesh {} --waypoints {} --resolution {:g} --tiled", self_path(), mesh, plan, o.resolution_m);
  const std::string mpirun =
      "env OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 mpirun -q --oversubscribe --bind-to none -n ";
  struct Row {
    int ranks, threads;
    AuditRun run;
  };
  std::vector<Row> rows;
  fmt::print("scale: city {:.0f} x {:.0f} m, about {:.1f} M triangles, cameras {}, target at {:g} m\n", o.size_m, o.size_m,
             o.triangles / 1e6, o.cameras, o.resolution_m);
  for (const int ranks : {1, 2})
    for (const int threads : {1, 2}) {
      if (ranks > 1 && !o.mpi) continue;
      const std::string out = fmt::format("{}/r{}t{}", dir, ranks, threads);
      const std::string cmd = fmt::format("{}{} --threads {} --out {} >{}.log 2>&1",
                                          ranks > 1 ? mpirun + std::to_string(ranks) + " " : "", audit, threads, out, out);
      rows.push_back({ranks, threads, run_child(cmd, out)});
      const auto& r = rows.back();
      fmt::print("  {} rank(s) x {} thread(s): {:7.1f} s (trace {:.1f} s), peak {:6.0f} MB per process\n", ranks, threads,
                 r.run.seconds, r.run.coverage["trace_seconds"].get<double>(), r.run.peak_mb);
      if (result_keys(r.run.coverage) != result_keys(rows.front().run.coverage))
        throw std::runtime_error("bench --scale: the runs wrote different coverage.json");
      std::filesystem::remove_all(out);
    }
  // Per-tile overhead: the same run with four times the tiles.
  const auto& base = rows[1].run;  // 1 rank, 2 threads
  const int tiles = base.tiles, rows_per_tile = base.rows_per_tile;
  const std::string fine_out = dir + "/fine";
  const AuditRun fine = run_child(fmt::format("{} --threads 2 --tile-rows {} --out {} >{}.log 2>&1", audit,
                                              std::max(4, rows_per_tile / 4), fine_out, fine_out),
                                  fine_out);
  const int fine_tiles = fine.tiles;
  const double per_tile = (fine.seconds - base.seconds) / std::max(1, fine_tiles - tiles);
  const double samples = base.coverage["samples"].get<double>();
  fmt::print("  samples {:.1f} M, {} tiles of {} rows; {} tiles: {:.1f} s -> per-tile overhead {:.3f} s\n", samples / 1e6, tiles,
             rows_per_tile, fine_tiles, fine.seconds, per_tile);
  if (o.mpi) {
    const double one = rows[0].run.seconds, two = rows[2].run.seconds;
    fmt::print("  2 ranks / 1 rank (1 thread each): {:.2f}x faster (target >= 1.7x); 2 threads / 1 thread: {:.2f}x\n", one / two,
               rows[0].run.seconds / rows[1].run.seconds);
    // N nodes: the serial part (inputs, the per-sample reduction and the files on rank 0) stays,
    // the trace divides by N, and N ranks cut at least 4 N tiles, each with its overhead.
    const double trace = rows[0].run.coverage["trace_seconds"].get<double>();
    const double serial = std::max(0.0, one - trace);
    const auto model = [&](int n) { return serial + trace / n + std::max(0.0, per_tile) * std::max(tiles, 4 * n) / n; };
    fmt::print(
        "  model (1 thread per node): T(N) = {:.1f} s + {:.1f} s / N + max(tiles, 4 N) x {:.3f} s / N; N = 2: {:.1f} s, "
        "N = 8: {:.1f} s, N = 64: {:.1f} s\n",
        serial, trace, std::max(0.0, per_tile), model(2), model(8), model(64));
  }
  std::filesystem::remove_all(dir);
}

}  // namespace vantage::bench
