// STYLE.md: includes only point down the module order, siblings do not include each other, and
// public headers use only std, Eigen and vantage. This test reads the sources to check it.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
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
}  // namespace

TEST(Layering, IncludesPointDownAndPublicHeadersStayClean) {
  const fs::path root(VANTAGE_SOURCE_DIR);
  const std::regex inc(R"(^\s*#\s*include\s*([<"])([^>"]+)[>"])");
  int files = 0;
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
        std::smatch m;
        if (!std::regex_search(line, m, inc)) continue;
        const std::string header = m[2];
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
}
