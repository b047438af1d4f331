// STYLE.md: includes only point down the module order, siblings do not include each other, public
// headers use only std, Eigen and vantage, each third-party library is included only behind its
// wall, and apps/ sees the library only through its public headers. This test reads the sources
// to check it.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <string>
#include <vector>

namespace fs = std::filesystem;

namespace {

// The stages, lowest first (DESIGN.md): an include may point to a lower rank or to its own module.
const std::map<std::string, int> kRank = {{"core", 0}, {"geometry", 1}, {"io", 2},       {"camera", 2}, {"scene", 2},
                                          {"site", 3}, {"coverage", 4}, {"optimize", 5}, {"plan", 6},   {"report", 7}};

// Who may include a third-party library: a header belongs to a library when its name starts with
// one of `headers`; a file may include it when its path (from the repository root) starts with
// one of `places`. Headers of no library here are not allowed anywhere (spdlog, for one: unused).
struct LibraryRule {
  const char* library;
  std::vector<std::string> headers;
  std::vector<std::string> places;
};
const std::vector<LibraryRule> kLibraries = {
    {"Eigen", {"Eigen/"}, {"include/vantage/", "src/"}},
    {"Embree", {"embree3/", "embree4/"}, {"src/scene/"}},
    {"assimp", {"assimp/"}, {"src/io/mesh"}},
    // GDAL in report/: coverage.tif and holes.geojson (georaster), coverage.gpkg and its styles.
    {"GDAL",
     {"gdal", "cpl_", "ogr"},
     {"src/io/", "src/report/georaster.cpp", "src/report/geopackage.cpp", "src/report/gpkg_styles.cpp",
      "src/report/gdal_support.hpp"}},
    {"PROJ", {"proj.h", "proj/"}, {"src/io/"}},
    {"OpenCV", {"opencv2/"}, {"src/report/"}},
    // NLopt: the altitude optimizer, and LIO's local search over a trajectory joint's tangent
    // (derivative-free BOBYQA over θ, ψ and two lengths; plan/trajectory/lio.cpp only).
    {"NLopt", {"nlopt"}, {"src/optimize/", "src/plan/trajectory/lio.cpp"}},
    {"CGAL", {"CGAL/"}, {"src/geometry/"}},
    {"nlohmann_json", {"nlohmann/"}, {"src/io/", "src/report/", "apps/bench/"}},
    {"pugixml", {"pugixml"}, {"src/io/"}},
    {"libzip", {"zip.h", "zipconf.h"}, {"src/io/"}},
    // exiv2: the photos' EXIF/XMP (audit --photos), and the photos test's own tag writer.
    {"exiv2", {"exiv2/"}, {"src/io/photo_exif.cpp", "tests/support/photo_writer.hpp"}},
    {"TBB", {"tbb/", "oneapi/tbb"}, {"src/core/"}},
    // MPI: the ranks of a tiled audit, behind coverage/mpi_world.hpp.
    {"MPI", {"mpi.h"}, {"src/coverage/mpi_world.cpp"}},
    {"fmt", {"fmt/"}, {"src/", "apps/"}},
    {"CLI11", {"CLI/"}, {"apps/"}},
    {"Google Benchmark", {"benchmark/"}, {"apps/bench/"}},
    // Optional, the reference for the Dubins lengths in tests/plan/dubins_test.cpp only.
    {"OMPL", {"ompl/"}, {"tests/"}},
    // FTZ/DAZ on the worker threads (core/parallel.cpp).
    {"x86 intrinsics", {"xmmintrin.h", "pmmintrin.h", "immintrin.h"}, {"src/core/"}},
    // The sanitizers' runtime interface: the isolated child sends its reports to a file
    // (sanitized builds only; core/isolated.cpp).
    {"sanitizer interface", {"sanitizer/"}, {"src/core/isolated.cpp"}},
    // The operating system: atomic writes and staging (io/), the process's malloc policy and the
    // terminal test for progress lines (the CLI), the benchmarks' process memory.
    // The budgets (physical RAM) and the isolated child of untrusted imports (fork, rlimits,
    // pipe, signals: core/budget.cpp, core/isolated.cpp); flock and pid checks of staging (io/);
    // the page size of /proc's memory figures (core/process_memory.cpp).
    {"POSIX",
     {"unistd.h", "fcntl.h", "malloc.h", "sys/", "poll.h", "signal.h"},
     {"src/io/", "src/core/budget.cpp", "src/core/isolated.cpp", "src/core/process_memory.cpp", "apps/vantage/main.cpp",
      "apps/vantage/options.cpp", "apps/bench/"}},
};

bool is_std(const std::string& h) {
  // Standard headers have no extension and no directory (<vector>, <cstdint> …).
  return h.find('/') == std::string::npos && h.find('.') == std::string::npos;
}

bool starts_with(const std::string& s, const std::string& prefix) { return s.rfind(prefix, 0) == 0; }

const LibraryRule* library_of(const std::string& header) {
  for (const LibraryRule& r : kLibraries)
    for (const std::string& h : r.headers)
      if (starts_with(header, h)) return &r;
  return nullptr;
}

bool allowed_here(const LibraryRule& rule, const std::string& file) {
  for (const std::string& p : rule.places)
    if (starts_with(file, p)) return true;
  return false;
}

struct Include {
  std::string header;
  bool quoted = false;  // "…" rather than <…>
};

/// The header named by an #include line (empty header when the line is none). Plain parsing:
/// GCC 12's <regex> trips -Wmaybe-uninitialized in the sanitizer build.
Include included_header(const std::string& line) {
  std::size_t k = line.find_first_not_of(" \t");
  if (k == std::string::npos || line[k] != '#') return {};
  k = line.find_first_not_of(" \t", k + 1);
  if (k == std::string::npos || line.compare(k, 7, "include") != 0) return {};
  k = line.find_first_not_of(" \t", k + 7);
  if (k == std::string::npos || (line[k] != '<' && line[k] != '"')) return {};
  const std::size_t end = line.find(line[k] == '<' ? '>' : '"', k + 1);
  if (end == std::string::npos) return {};
  return {line.substr(k + 1, end - k - 1), line[k] == '"'};
}

const fs::path kRoot(VANTAGE_SOURCE_DIR);

/// Calls f(path from the root, "path:line", include) for every #include of the files under `top`.
/// Returns the number of files read.
int for_each_include(const char* top, const std::function<void(const std::string&, const std::string&, const Include&)>& f) {
  int files = 0;
  if (!fs::exists(kRoot / top)) return 0;
  for (const auto& e : fs::recursive_directory_iterator(kRoot / top)) {
    if (!e.is_regular_file()) continue;
    const std::string rel = fs::relative(e.path(), kRoot).generic_string();
    std::ifstream in(e.path());
    std::string line;
    int lineno = 0;
    while (std::getline(in, line)) {
      ++lineno;
      const Include inc = included_header(line);
      if (!inc.header.empty()) f(rel, rel + ":" + std::to_string(lineno), inc);
    }
    ++files;
  }
  return files;
}

/// The module of a file under src/ or include/vantage/ (its first folder there).
std::string module_of(const std::string& rel) {
  const std::string tail = starts_with(rel, "src/") ? rel.substr(4) : rel.substr(std::string("include/vantage/").size());
  return tail.substr(0, tail.find('/'));
}

/// The module a "vantage/<module>/…" include points to.
std::string target_module(const std::string& header) { return header.substr(8, header.find('/', 8) - 8); }

/// A third-party (or system) header in `file`: "" when allowed there, else why not.
std::string third_party_problem(const std::string& file, const std::string& header) {
  const LibraryRule* rule = library_of(header);
  if (!rule) return "includes " + header + ", which belongs to no library this project allows";
  if (!allowed_here(*rule, file)) return "must not include " + std::string(rule->library) + " (" + header + ")";
  return "";
}

}  // namespace

TEST(Layering, IncludesPointDownAndPublicHeadersStayClean) {
  int includes = 0;
  int files = 0;
  for (const char* top : {"include/vantage", "src"}) {
    files += for_each_include(top, [&](const std::string& rel, const std::string& where, const Include& inc) {
      const std::string module = module_of(rel);
      ASSERT_TRUE(kRank.count(module)) << "unknown module folder of " << rel;
      ++includes;
      if (starts_with(inc.header, "vantage/")) {
        const std::string target = target_module(inc.header);
        ASSERT_TRUE(kRank.count(target)) << where << " includes unknown module " << inc.header;
        EXPECT_LE(kRank.at(target), kRank.at(module)) << where << ": " << module << " must not include " << inc.header;
        if (target != module) {
          EXPECT_LT(kRank.at(target), kRank.at(module)) << where << ": sibling modules must not include each other";
        }
      } else if (starts_with(rel, "include/")) {
        EXPECT_TRUE(is_std(inc.header) || starts_with(inc.header, "Eigen/"))
            << where << ": public header includes third-party " << inc.header;
      }
    });
  }
  EXPECT_GT(files, 40);
  EXPECT_GT(includes, 3 * files) << "the include parser finds too few includes";
}

TEST(Layering, ThirdPartyHeadersStayBehindTheirWalls) {
  int third_party = 0;
  for (const char* top : {"include/vantage", "src"}) {
    for_each_include(top, [&](const std::string& rel, const std::string& where, const Include& inc) {
      if (is_std(inc.header) || starts_with(inc.header, "vantage/")) return;
      if (inc.quoted) {
        // A private header: next to the file, or "<module>/…" from src/, of the file's own module.
        const bool beside = fs::exists((kRoot / rel).parent_path() / inc.header);
        const bool own_module =
            starts_with(rel, "src/") && starts_with(inc.header, module_of(rel) + "/") && fs::exists(kRoot / "src" / inc.header);
        EXPECT_TRUE(beside || own_module) << where << ": \"" << inc.header
                                          << "\" is no private header of this module (use <> for libraries)";
        return;
      }
      ++third_party;
      const std::string problem = third_party_problem(rel, inc.header);
      EXPECT_TRUE(problem.empty()) << where << ": " << problem;
    });
  }
  // Embree, assimp, GDAL, PROJ, OpenCV, NLopt, CGAL, TBB … are all included somewhere.
  EXPECT_GT(third_party, 20) << "the include parser finds too few third-party includes";
}

TEST(Layering, RulesKnowTheLibrariesTheyNameAndNoHeaderTwice) {
  // The table itself: a header prefix in two rules would make the first one win silently.
  std::map<std::string, std::string> owner;
  for (const LibraryRule& r : kLibraries)
    for (const std::string& h : r.headers) {
      for (const auto& [other, lib] : owner)
        EXPECT_FALSE(starts_with(h, other) || starts_with(other, h))
            << h << " (" << r.library << ") overlaps " << other << " (" << lib << ")";
      owner[h] = r.library;
    }
  EXPECT_EQ(library_of("embree3/rtcore.h")->library, std::string("Embree"));
  EXPECT_EQ(library_of("ogrsf_frmts.h")->library, std::string("GDAL"));
  EXPECT_EQ(library_of("spdlog/spdlog.h"), nullptr);
  EXPECT_EQ(third_party_problem("src/scene/scene.cpp", "embree3/rtcore.h"), "");
  EXPECT_NE(third_party_problem("src/coverage/visibility.cpp", "embree3/rtcore.h"), "");
  EXPECT_NE(third_party_problem("src/io/dem.cpp", "assimp/scene.h"), "");
}

TEST(Layering, AppsIncludeOnlyPublicHeadersAndCli) {
  // apps/vantage/: std, vantage/ public headers, CLI11, fmt and its own headers; apps/bench/ may
  // also use Google Benchmark, nlohmann_json and the OS (both by
  // the table above). Every offender is listed in one message.
  std::vector<std::string> offenders;
  int includes = 0;
  const int files = for_each_include("apps", [&](const std::string& rel, const std::string& where, const Include& inc) {
    ++includes;
    if (is_std(inc.header)) return;
    if (starts_with(inc.header, "vantage/")) {
      const bool ok = kRank.count(target_module(inc.header)) && fs::exists(kRoot / "include" / inc.header);
      if (!ok) offenders.push_back(where + ": " + inc.header + " is no public header of the library");
      return;
    }
    if (inc.quoted) {
      // The CLI registers the benchmarks (`vantage bench`): apps/vantage may name apps/bench's
      // entry header, nothing else of it; apps/bench names nothing of apps/vantage.
      if (starts_with(rel, "apps/vantage/") && inc.header == "bench/bench.hpp") return;
      if (!fs::exists((kRoot / rel).parent_path() / inc.header))
        offenders.push_back(where + ": \"" + inc.header + "\" is not a header of this program's own folder");
      return;
    }
    const std::string problem = third_party_problem(rel, inc.header);
    if (!problem.empty()) offenders.push_back(where + ": " + problem);
  });
  EXPECT_GT(files, 5);
  EXPECT_GT(includes, 2 * files) << "the include parser finds too few includes";
  std::string list;
  for (const std::string& o : offenders) list += "\n  " + o;
  EXPECT_TRUE(offenders.empty()) << offenders.size() << " includes in apps/ break the wall:" << list;
}
