// pitchfork's pairing, written down: every public header include/vantage/X/Y.hpp has its source
// src/X/Y.cpp beside it, or is header-only — listed below, and declaring no out-of-line free
// function (whose definition would then live under another name).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

namespace fs = std::filesystem;

namespace {

const fs::path kRoot(VANTAGE_SOURCE_DIR);

// Headers with no source: types, constants, inline functions and templates only.
const std::set<std::string> kHeaderOnly = {
    "core/aligned_vector.hpp", "core/clock.hpp",      "core/default_init_vector.hpp",
    "core/exact_sum.hpp",      "core/quantile.hpp",   "core/rng.hpp",
    "core/types.hpp",          "coverage/result.hpp", "plan/turns.hpp",
    "scene/ray_packet.hpp",
};

std::string text_of(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// Free functions declared at namespace scope (column 0) and not defined there: `Site load_site(…);`.
// Comments are dropped first; inline and template definitions end in a body, members are indented.
std::vector<std::string> out_of_line_declarations(std::string text) {
  text = std::regex_replace(text, std::regex("//[^\n]*"), "");
  static const std::regex decl(
      R"((^|\n)(?!inline\b|template\b|constexpr\b|static\b|using\b|namespace\b|struct\b|class\b|enum\b|typedef\b|#|\})[A-Za-z_][^;{}()\n]*\([^;{}]*\)\s*(const\s*)?(noexcept\s*)?;)");
  std::vector<std::string> out;
  for (std::sregex_iterator it(text.begin(), text.end(), decl), end; it != end; ++it) out.push_back(it->str().substr(0, 80));
  return out;
}

}  // namespace

TEST(HeaderPairing, EveryPublicHeaderHasItsSourceOrIsHeaderOnly) {
  int headers = 0, paired = 0;
  for (const auto& e : fs::recursive_directory_iterator(kRoot / "include" / "vantage")) {
    if (!e.is_regular_file() || e.path().extension() != ".hpp") continue;
    ++headers;
    const std::string rel = fs::relative(e.path(), kRoot / "include" / "vantage").generic_string();
    const fs::path source = kRoot / "src" / fs::path(rel).replace_extension(".cpp");
    if (fs::exists(source)) {
      ++paired;
      EXPECT_FALSE(kHeaderOnly.count(rel)) << rel << " has " << source << ": take it off the header-only list";
      continue;
    }
    EXPECT_TRUE(kHeaderOnly.count(rel)) << "include/vantage/" << rel << " has no src/"
                                        << fs::path(rel).replace_extension(".cpp").generic_string()
                                        << ": name its source after it, or list it as header-only";
    for (const auto& d : out_of_line_declarations(text_of(e.path())))
      ADD_FAILURE() << rel << " is listed as header-only but declares '" << d << "' (defined elsewhere)";
  }
  EXPECT_GT(headers, 100);
  EXPECT_GT(paired, 90);
  for (const auto& h : kHeaderOnly)
    EXPECT_TRUE(fs::exists(kRoot / "include" / "vantage" / h)) << h << " is gone: drop it from the list";
}

// The detector is not vacuous: it finds the free functions of headers that have sources.
TEST(HeaderPairing, TheDeclarationDetectorFindsFreeFunctions) {
  EXPECT_FALSE(out_of_line_declarations(text_of(kRoot / "include/vantage/io/camera_events.hpp")).empty());
  EXPECT_FALSE(out_of_line_declarations(text_of(kRoot / "include/vantage/io/waypoints_csv.hpp")).empty());
  EXPECT_FALSE(out_of_line_declarations(text_of(kRoot / "include/vantage/core/process_memory.hpp")).empty());
  EXPECT_TRUE(
      out_of_line_declarations("inline double f(int x) { return x; }\ntemplate <class T>\nT g(T t) {\n  return t;\n}\n").empty());
  EXPECT_EQ(out_of_line_declarations("namespace a {\nstd::vector<int> read_it(const std::string& path,\n  int n);\n}\n").size(),
            1u);
}
