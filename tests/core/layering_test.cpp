// STYLE.md: includes only point down the module order, siblings do not include each other, and
// public headers use only std, Eigen and vantage. This test reads the sources to check it.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <string>

namespace fs = std::filesystem;

namespace {
const std::map<std::string, int> kRank = {{"core", 0},     {"geometry", 1}, {"io", 2},   {"camera", 2}, {"scene", 2},
                                          {"coverage", 3}, {"optimize", 4}, {"plan", 5}, {"report", 6}};

bool is_std_or_eigen(const std::string& h) {
  if (h.rfind("Eigen/", 0) == 0) return true;
  // Standard headers have no extension and no directory (<vector>, <cstdint> …).
  return h.find('/') == std::string::npos && h.find('.') == std::string::npos;
}
/// The header named by an #include line ("" when the line is none). Plain parsing: GCC 12's
/// <regex> trips -Wmaybe-uninitialized in the sanitizer build.
std::string included_header(const std::string& line) {
  std::size_t k = line.find_first_not_of(" \t");
  if (k == std::string::npos || line[k] != '#') return "";
  k = line.find_first_not_of(" \t", k + 1);
  if (k == std::string::npos || line.compare(k, 7, "include") != 0) return "";
  k = line.find_first_not_of(" \t", k + 7);
  if (k == std::string::npos || (line[k] != '<' && line[k] != '"')) return "";
  const std::size_t end = line.find(line[k] == '<' ? '>' : '"', k + 1);
  return end == std::string::npos ? "" : line.substr(k + 1, end - k - 1);
}
}  // namespace

TEST(Layering, IncludesPointDownAndPublicHeadersStayClean) {
  const fs::path root(VANTAGE_SOURCE_DIR);
  int files = 0, includes = 0;
  for (const char* top : {"include/vantage", "src"}) {
    for (const auto& e : fs::recursive_directory_iterator(root / top)) {
      if (!e.is_regular_file()) continue;
      const fs::path rel = fs::relative(e.path(), root / top);
      const std::string module = rel.begin()->string();
      ASSERT_TRUE(kRank.count(module)) << "unknown module folder " << e.path();
      const bool is_public = std::string(top) == "include/vantage";
      std::ifstream in(e.path());
      std::string line;
      int lineno = 0;
      while (std::getline(in, line)) {
        ++lineno;
        const std::string header = included_header(line);
        if (header.empty()) continue;
        ++includes;
        const std::string where = e.path().string() + ":" + std::to_string(lineno);
        if (header.rfind("vantage/", 0) == 0) {
          const std::string target = header.substr(8, header.find('/', 8) - 8);
          ASSERT_TRUE(kRank.count(target)) << where << " includes unknown module " << header;
          EXPECT_LE(kRank.at(target), kRank.at(module)) << where << ": " << module << " must not include " << header;
          if (target != module) {
            EXPECT_LT(kRank.at(target), kRank.at(module)) << where << ": sibling modules must not include each other";
          }
        } else if (is_public) {
          EXPECT_TRUE(is_std_or_eigen(header)) << where << ": public header includes third-party " << header;
        }
      }
      ++files;
    }
  }
  EXPECT_GT(files, 40);
  EXPECT_GT(includes, 3 * files) << "the include parser finds too few includes";
}
