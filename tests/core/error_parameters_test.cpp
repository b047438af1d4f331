// Library errors name parameters, not CLI flags (issue 26): "`uavs` must be at least 1", which
// the CLI shows as "--uavs must be at least 1" (apps/vantage/parameter_flags.cpp). This test reads
// the throw statements of src/ and include/ and fails on a string literal in one that spells a
// flag ("--name"), and on a backquoted parameter the CLI's table cannot map to its flag.
#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <vector>

namespace fs = std::filesystem;

namespace {

const fs::path kRoot(VANTAGE_SOURCE_DIR);

std::string read(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

bool word_char(char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_'; }

// The end of the statement that starts at `at` (its ';' outside brackets and literals).
std::size_t statement_end(const std::string& s, std::size_t at) {
  int depth = 0;
  for (std::size_t j = at; j < s.size(); ++j) {
    const char c = s[j];
    if (c == '"' || c == '\'') {
      for (++j; j < s.size() && s[j] != c; ++j)
        if (s[j] == '\\') ++j;
    } else if (c == '(' || c == '{' || c == '[') {
      ++depth;
    } else if (c == ')' || c == '}' || c == ']') {
      --depth;
    } else if (c == ';' && depth <= 0) {
      return j;
    }
  }
  return s.size();
}

// The string literals of s[from, to).
std::vector<std::string> literals(const std::string& s, std::size_t from, std::size_t to) {
  std::vector<std::string> out;
  for (std::size_t j = from; j < to; ++j) {
    if (s[j] == '\'') {
      for (++j; j < to && s[j] != '\''; ++j)
        if (s[j] == '\\') ++j;
    } else if (s[j] == '"') {
      std::string lit;
      for (++j; j < to && s[j] != '"'; ++j) {
        if (s[j] == '\\') lit += s[j++];
        lit += s[j];
      }
      out.push_back(lit);
    }
  }
  return out;
}

struct ThrownText {
  std::string where;  // file:line
  std::string literal;
};

// Every string literal of every throw statement (throw …, throw_usage_error(…), throw_input_error(…),
// throw_io_error(…)) outside comments.
std::vector<ThrownText> thrown_literals() {
  std::vector<ThrownText> out;
  for (const char* top : {"src", "include"})
    for (const auto& e : fs::recursive_directory_iterator(kRoot / top)) {
      const std::string ext = e.path().extension().string();
      if (!e.is_regular_file() || (ext != ".cpp" && ext != ".hpp")) continue;
      const std::string s = read(e.path());
      for (std::size_t at = s.find("throw"); at != std::string::npos; at = s.find("throw", at + 1)) {
        if (at > 0 && word_char(s[at - 1])) continue;
        const std::size_t line_start = s.rfind('\n', at) == std::string::npos ? 0 : s.rfind('\n', at) + 1;
        if (s.substr(line_start, at - line_start).find("//") != std::string::npos) continue;
        const std::size_t end = statement_end(s, at + 5);
        const int line = 1 + int(std::count(s.begin(), s.begin() + long(at), '\n'));
        for (const auto& lit : literals(s, at, end))
          out.push_back({fs::relative(e.path(), kRoot).string() + ":" + std::to_string(line), lit});
        at = end;
      }
    }
  return out;
}

// "--name" with a letter after the dashes and no word character or dash before them.
bool spells_flag(const std::string& t) {
  for (std::size_t k = t.find("--"); k != std::string::npos; k = t.find("--", k + 1))
    if ((k == 0 || (!word_char(t[k - 1]) && t[k - 1] != '-')) && k + 2 < t.size() && std::islower(static_cast<unsigned char>(t[k + 2])))
      return true;
  return false;
}

TEST(ErrorParameters, FindsTheThrowStatementsItChecks) {
  // The scan itself: it must see the library's errors (hundreds of them), or it checks nothing.
  const auto found = thrown_literals();
  EXPECT_GT(found.size(), 300u);
  std::size_t named = 0;
  for (const auto& t : found) named += t.literal.find('`') != std::string::npos;
  EXPECT_GT(named, 100u) << "the library's errors name their parameters in backquotes";
  EXPECT_TRUE(spells_flag("--uavs must be at least 1"));
  EXPECT_TRUE(spells_flag("give --crs/--origin"));
  EXPECT_FALSE(spells_flag("`uavs` must be at least 1"));
  EXPECT_FALSE(spells_flag("a---b, x--y, ---"));
}

TEST(ErrorParameters, NoLibraryErrorSpellsACliFlag) {
  std::string bad;
  for (const auto& t : thrown_literals())
    if (spells_flag(t.literal)) bad += t.where + ": \"" + t.literal + "\"\n";
  EXPECT_TRUE(bad.empty()) << "library errors name parameters (`name`), the CLI maps them to flags:\n" << bad;
}

TEST(ErrorParameters, EveryNamedParameterHasACliFlag) {
  // The CLI's table, read as text: {"parameter", "--flag"} rows.
  const std::string table = read(kRoot / "apps/vantage/parameter_flags.cpp");
  std::set<std::string> mapped;
  std::vector<std::string> rows;
  for (std::size_t at = table.find("{\""); at != std::string::npos; at = table.find("{\"", at + 1)) {
    const std::size_t close = table.find('"', at + 2);
    if (table.compare(close, 5, "\", \"-") == 0) rows.push_back(table.substr(at + 2, close - at - 2));
  }
  mapped.insert(rows.begin(), rows.end());
  ASSERT_GT(mapped.size(), 50u);
  // flag_of_parameter searches the rows by bisection: sorted, each parameter once.
  EXPECT_TRUE(std::is_sorted(rows.begin(), rows.end()));
  EXPECT_EQ(mapped.size(), rows.size());
  std::string missing;
  for (const auto& t : thrown_literals())
    for (std::size_t open = t.literal.find('`'); open != std::string::npos; open = t.literal.find('`', open + 1)) {
      std::size_t close = open + 1;
      while (close < t.literal.size() && word_char(t.literal[close])) ++close;
      if (close == open + 1 || close >= t.literal.size() || t.literal[close] != '`') continue;
      const std::string name = t.literal.substr(open + 1, close - open - 1);
      if (!mapped.count(name)) missing += t.where + ": `" + name + "`\n";
      open = close;
    }
  EXPECT_TRUE(missing.empty()) << "parameters named by library errors with no flag in apps/vantage/parameter_flags.cpp:\n"
                               << missing;
}

}  // namespace
