// libFuzzer target for one reader, chosen at compile time by VANTAGE_FUZZ_READER (see
// tests/fuzz/CMakeLists.txt). Readers take paths, so each input is written to a file with the
// reader's extension first. Any vantage::Error is an accepted outcome; a crash, a sanitizer
// report, a leak or another exception type is a finding.
#include <sys/stat.h>
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <fstream>
#include <string>

#include "vantage/core/budget.hpp"
#include "vantage/core/error.hpp"
#include "vantage/io/area_geojson.hpp"
#include "vantage/io/flight_plan.hpp"
#include "vantage/io/mesh.hpp"
#include "vantage/io/obstacles.hpp"
#include "vantage/io/waypoints_csv.hpp"
#ifdef VANTAGE_FUZZ_MISSION
#include <CLI/CLI.hpp>

#include "commands.hpp"
#include "mission_file.hpp"
#endif

namespace {

std::string scratch(const char* extension) {
  static const std::string dir = [] {
    const std::string d = "/tmp/vantage_fuzz_" + std::to_string(::getpid());
    ::mkdir(d.c_str(), 0700);
    return d;
  }();
  return dir + "/input" + extension;
}

void write(const std::string& path, const std::uint8_t* data, std::size_t size) {
  std::ofstream(path, std::ios::binary | std::ios::trunc).write(reinterpret_cast<const char*>(data), std::streamsize(size));
}

}  // namespace

// Small budgets: a fuzzer's findings are about crashes, not about a 4 GB allocation.
vantage::Budget fuzz_budget() { return vantage::Budget(0.0, 0.0, std::size_t(1) << 30); }

extern "C" int LLVMFuzzerInitialize(int*, char***) { return 0; }

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace vantage;
  try {
#if defined(VANTAGE_FUZZ_PLAN)
    // One target per plan format: the extension picks the reader.
    const std::string path = scratch(VANTAGE_FUZZ_PLAN);
    write(path, data, size);
    io::PlanReadOptions ro;
    ro.budget = fuzz_budget();
    (void)io::read_flight_plan(path, ro);
#elif defined(VANTAGE_FUZZ_WAYPOINTS)
    const std::string path = scratch(".csv");
    write(path, data, size);
    (void)io::read_waypoints_csv(path);
#elif defined(VANTAGE_FUZZ_AREA)
    const std::string path = scratch(".geojson");
    write(path, data, size);
    (void)io::read_area_file(path);
#elif defined(VANTAGE_FUZZ_OBSTACLES)
    const std::string path = scratch(".geojson");
    write(path, data, size);
    (void)io::read_footprints_geojson(path);
#elif defined(VANTAGE_FUZZ_MESH)
    // The first byte picks the importer; the rest is the file.
    static const char* const kExt[] = {".obj", ".ply", ".stl", ".off", ".gltf", ".dae"};
    if (size == 0) return 0;
    const std::string path = scratch(kExt[data[0] % (sizeof kExt / sizeof *kExt)]);
    write(path, data + 1, size - 1);
    io::MeshLoadOptions o;
    o.import_seconds = 2.0;  // well inside libFuzzer's -timeout: a hang is the guard's to report
    o.budget = fuzz_budget();
    (void)io::load_mesh(path, o);
#elif defined(VANTAGE_FUZZ_MISSION)
    static CLI::App* app = [] {
      auto* a = new CLI::App("fuzz");
      vantage::cli::setup_mesh(*a);
      vantage::cli::setup_audit(*a);
      vantage::cli::setup_optimize(*a);
      vantage::cli::setup_report(*a);
      vantage::cli::setup_plan(*a);
      return a;
    }();
    const std::string path = scratch(".toml");
    write(path, data, size);
    vantage::cli::check_mission_file(*app, path);
#else
#error "define the reader to fuzz"
#endif
  } catch (const vantage::Error&) {
  }
  return 0;
}
