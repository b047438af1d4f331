// The manual in docs/ against the program: every option every `--help` lists is on its command's
// page, and the README's map of the manual and the pages' links all resolve.
#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "support/cli.hpp"

namespace fs = std::filesystem;
using vantage::testing::run_cli;
using vantage::testing::slurp;
using vantage::testing::temp_dir;

namespace {

const fs::path kRoot(VANTAGE_SOURCE_DIR);

struct Help {
  std::vector<std::string> options;      ///< long names, `--help` left out
  std::vector<std::string> subcommands;  ///< names
};

// CLI11's layout: a section header ("Options:", "Subcommands:") at column 0, its entries indented
// by two spaces ("  -q,--quiet   …", "  audit   …"); a wrapped description is indented further.
Help parse_help(const std::string& text) {
  Help h;
  std::istringstream in(text);
  std::string line, section;
  static const std::regex option(R"(^  (?:-\w,)?(--[A-Za-z0-9][\w-]*))"), sub(R"(^  ([a-z][\w-]*)\s)");
  while (std::getline(in, line)) {
    if (!line.empty() && line[0] != ' ' && line.back() == ':') {
      section = line.substr(0, line.size() - 1);
      continue;
    }
    std::smatch m;
    if (section == "Options" && std::regex_search(line, m, option) && m[1] != "--help") h.options.push_back(m[1]);
    if (section == "Subcommands" && std::regex_search(line, m, sub)) h.subcommands.push_back(m[1]);
  }
  return h;
}

// `vantage plan tour` → docs/plan-tour.md, else its parent's page (docs/mesh.md holds mesh city,
// mountains and plane); the global options are on docs/cli.md.
fs::path page_of(const std::vector<std::string>& command) {
  if (command.empty()) return kRoot / "docs" / "cli.md";
  std::string name;
  for (const auto& word : command) name += (name.empty() ? "" : "-") + word;
  const fs::path own = kRoot / "docs" / (name + ".md");
  if (fs::exists(own) || command.size() == 1) return own;
  return kRoot / "docs" / (command.front() + ".md");
}

// The option as a whole word: `--max-gsd` is not found inside `--max-gsd-ratio`.
bool mentions(const std::string& page, const std::string& option) {
  for (auto at = page.find(option); at != std::string::npos; at = page.find(option, at + 1)) {
    const std::size_t end = at + option.size();
    if (end == page.size() || !(std::isalnum(static_cast<unsigned char>(page[end])) || page[end] == '-' || page[end] == '_'))
      return true;
  }
  return false;
}

// GitHub's heading anchors: lower case, punctuation dropped (hyphens and underscores kept),
// each space a hyphen.
std::string anchor_of(const std::string& heading) {
  std::string a;
  for (std::size_t i = 0; i < heading.size(); ++i) {
    const unsigned char c = static_cast<unsigned char>(heading[i]);
    if (c >= 0x80) continue;  // non-ASCII punctuation (—, ×) is dropped too
    if (std::isalnum(c) || c == '-' || c == '_') a += static_cast<char>(std::tolower(c));
    else if (c == ' ') a += '-';
  }
  return a;
}

std::set<std::string> anchors(const std::string& markdown) {
  std::set<std::string> out;
  std::istringstream in(markdown);
  std::string line;
  bool fenced = false;
  while (std::getline(in, line)) {
    if (line.rfind("```", 0) == 0) fenced = !fenced;
    if (fenced || line.empty() || line[0] != '#') continue;
    const auto text = line.find_first_not_of('#');
    if (text != std::string::npos) out.insert(anchor_of(line.substr(text + 1)));
  }
  return out;
}

struct Link {
  std::string target;  ///< as written: path[#anchor]
  int line = 0;
};

std::vector<Link> links_in(const std::string& markdown) {
  std::vector<Link> out;
  static const std::regex link(R"(\]\(([^)\s]+)\))");
  std::istringstream in(markdown);
  std::string line;
  int n = 0;
  while (std::getline(in, line)) {
    ++n;
    for (std::sregex_iterator it(line.begin(), line.end(), link), end; it != end; ++it) out.push_back({(*it)[1], n});
  }
  return out;
}

}  // namespace

TEST(Docs, EveryHelpOptionIsOnItsCommandsPage) {
  const std::string dir = temp_dir("docs_help");
  std::vector<std::vector<std::string>> todo{{}};
  int leaves = 0, checked = 0;
  while (!todo.empty()) {
    const auto command = todo.back();
    todo.pop_back();
    std::string args;
    for (const auto& word : command) args += word + " ";
    const auto r = run_cli(args + "--help", dir);
    ASSERT_EQ(r.exit_code, 0) << args << r.err;
    const Help help = parse_help(r.out);
    for (const auto& sub : help.subcommands) {
      auto next = command;
      next.push_back(sub);
      todo.push_back(next);
    }
    if (!help.subcommands.empty() && !command.empty()) continue;  // `plan`, `mesh`: only their subcommands have options
    ++leaves;
    const fs::path page = page_of(command);
    ASSERT_TRUE(fs::exists(page)) << "vantage " << args << "has no manual page " << page;
    const std::string text = slurp(page.string());
    for (const auto& option : help.options) {
      ++checked;
      EXPECT_TRUE(mentions(text, option)) << "vantage " << args << option << " is not in " << page.filename();
    }
  }
  // audit, optimize, bench, report, paper, 4 plan and 4 mesh subcommands, and the global options.
  EXPECT_GE(leaves, 14);
  EXPECT_GE(checked, 300);
}

TEST(Docs, ReadmeMapsEveryPageAndEveryLinkResolves) {
  const std::string readme = slurp((kRoot / "README.md").string());
  ASSERT_FALSE(readme.empty());
  const auto lines = std::count(readme.begin(), readme.end(), '\n');
  EXPECT_LE(lines, 300) << "the README is the front door; the manual is docs/";

  std::set<fs::path> linked_from_readme;
  std::vector<fs::path> files{kRoot / "README.md"};
  for (const auto& e : fs::directory_iterator(kRoot / "docs"))
    if (e.path().extension() == ".md") files.push_back(e.path());
  ASSERT_GE(files.size(), 20u);

  for (const auto& file : files) {
    const std::string text = slurp(file.string());
    for (const auto& link : links_in(text)) {
      if (link.target.rfind("http://", 0) == 0 || link.target.rfind("https://", 0) == 0) continue;
      const auto hash = link.target.find('#');
      const std::string path = link.target.substr(0, hash),
                        anchor = hash == std::string::npos ? "" : link.target.substr(hash + 1);
      const fs::path target = path.empty() ? file : fs::weakly_canonical(file.parent_path() / path);
      const std::string where = file.filename().string() + ":" + std::to_string(link.line) + ": " + link.target;
      ASSERT_TRUE(fs::exists(target)) << where << " does not exist";
      if (!anchor.empty()) {
        ASSERT_EQ(target.extension(), ".md") << where;
        EXPECT_TRUE(anchors(slurp(target.string())).count(anchor)) << where << ": no such heading";
      }
      if (file.filename() == "README.md" && target.parent_path() == fs::weakly_canonical(kRoot / "docs"))
        linked_from_readme.insert(target);
    }
  }
  for (std::size_t i = 1; i < files.size(); ++i)
    EXPECT_TRUE(linked_from_readme.count(fs::weakly_canonical(files[i])))
        << files[i].filename() << " is not linked from README.md";
}

// The README keeps the two quick-start commands exactly.
TEST(Docs, ReadmeStartsWithTheTwoQuickStartCommands) {
  const std::string readme = slurp((kRoot / "README.md").string());
  EXPECT_NE(readme.find("\nmake demo   #"), std::string::npos);
  EXPECT_NE(readme.find("\nmake test   #"), std::string::npos);
}
