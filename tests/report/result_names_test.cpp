// report/ knows a result file by its kind, not by its name: the one table of result files
// (src/report/result_kinds.cpp) maps names to kinds, and nothing else compares a file name with
// a "….json" literal. This test reads the sources to check it (as tests/core/layering_test.cpp
// does for the includes).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

namespace fs = std::filesystem;

namespace {

bool is_space(char c) { return c == ' ' || c == '\t'; }

/// The places in `line` where a string literal ending in ".json" is compared with == or != (on
/// either side). Plain scanning: literals with escaped quotes are not result file names.
std::vector<std::size_t> name_comparisons(const std::string& line) {
  std::vector<std::size_t> found;
  for (std::size_t open = line.find('"'); open != std::string::npos;) {
    const std::size_t close = line.find('"', open + 1);
    if (close == std::string::npos) break;
    const std::string literal = line.substr(open + 1, close - open - 1);
    if (literal.size() > 5 && literal.compare(literal.size() - 5, 5, ".json") == 0) {
      std::size_t b = open;
      while (b > 0 && is_space(line[b - 1])) --b;
      std::size_t a = close + 1;
      while (a < line.size() && is_space(line[a])) ++a;
      const bool before = b >= 2 && (line.compare(b - 2, 2, "==") == 0 || line.compare(b - 2, 2, "!=") == 0);
      const bool after = a + 1 < line.size() && (line.compare(a, 2, "==") == 0 || line.compare(a, 2, "!=") == 0);
      if (before || after) found.push_back(open);
    }
    open = line.find('"', close + 1);
  }
  return found;
}

}  // namespace

TEST(ResultNames, TheScannerFindsComparisonsOnEitherSide) {
  EXPECT_EQ(name_comparisons("if (r.name == \"tour.json\") return;").size(), 1u);
  EXPECT_EQ(name_comparisons("x = \"fleet.json\" != name || name==\"a.json\";").size(), 2u);
  EXPECT_TRUE(name_comparisons("out.path(\"coverage.json\"); // coverage.json == the audit").empty());
  EXPECT_TRUE(name_comparisons("if (kind == ResultKind::kTour) s = \"tour.json\";").empty());
}

TEST(ResultNames, ReportComparesNoResultFileNameAsAString) {
  const fs::path root(VANTAGE_SOURCE_DIR);
  int files = 0;
  for (const char* top : {"src/report", "include/vantage/report"}) {
    ASSERT_TRUE(fs::is_directory(root / top)) << top;
    for (const auto& e : fs::recursive_directory_iterator(root / top)) {
      if (!e.is_regular_file()) continue;
      const std::string ext = e.path().extension().string();
      if (ext != ".cpp" && ext != ".hpp") continue;
      ++files;
      std::ifstream in(e.path());
      std::string line;
      int lineno = 0;
      while (std::getline(in, line)) {
        ++lineno;
        for (std::size_t at : name_comparisons(line))
          ADD_FAILURE() << fs::relative(e.path(), root).generic_string() << ":" << lineno << ":" << at + 1
                        << ": a result file tested by its name; use its kind (src/report/result_kinds.hpp): " << line;
      }
    }
  }
  EXPECT_GT(files, 30);
}
