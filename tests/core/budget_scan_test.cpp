// The library reads no process-global budget of time or memory (issue 26): every long call takes
// a Budget value, so two calls may run under two budgets (deadlines, memory limits) and one may
// be cancelled. This test reads the
// sources of src/ and include/ and fails on the old global API or on a Budget kept at namespace
// scope (a global, a static, a thread_local) — the ways a budget would become ambient again.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <regex>
#include <string>
#include <vector>

namespace fs = std::filesystem;

namespace {

const fs::path kRoot(VANTAGE_SOURCE_DIR);

const char* const kOldMemoryApi =
    R"(\b(memory_budget_bytes|set_memory_budget_bytes|memory_budget_given|g_memory_budget)\b|([(,=!;{]|\breturn|^)\s*(vantage::)?check_memory\s*\()";

struct Finding {
  std::string file;
  int line;
  std::string text;
};

std::vector<Finding> scan(const std::regex& pattern) {
  std::vector<Finding> out;
  for (const char* top : {"src", "include"})
    for (const auto& e : fs::recursive_directory_iterator(kRoot / top)) {
      const std::string ext = e.path().extension().string();
      if (!e.is_regular_file() || (ext != ".cpp" && ext != ".hpp")) continue;
      std::ifstream in(e.path());
      std::string line;
      for (int n = 1; std::getline(in, line); ++n) {
        const auto comment = line.find("//");
        const std::string code = comment == std::string::npos ? line : line.substr(0, comment);
        if (std::regex_search(code, pattern)) out.push_back({fs::relative(e.path(), kRoot).string(), n, line});
      }
    }
  return out;
}

std::string describe(const std::vector<Finding>& found) {
  std::string s;
  for (const auto& f : found) s += f.file + ":" + std::to_string(f.line) + ": " + f.text + "\n";
  return s;
}

TEST(BudgetScan, NoProcessGlobalTimeBudgetInTheLibrary) {
  // The functions of the process-wide budget this issue removed, and a free seconds_left().
  const std::regex old_api(
      R"(\b(set_time_budget_seconds|time_budget_seconds|time_budget_spent|time_budget_stopped|time_budget_exceeded|check_time_budget)\b|([(,=!]|\breturn)\s*seconds_left\s*\()");
  const auto found = scan(old_api);
  EXPECT_TRUE(found.empty()) << "the library reads a process-global time budget:\n" << describe(found);
}

TEST(BudgetScan, NoProcessGlobalMemoryBudgetInTheLibrary) {
  // The process-wide memory cap this issue removed, and a free check_memory() (which read it):
  // a memory check is a member of the Budget the call was given.
  const auto found = scan(std::regex(kOldMemoryApi));
  EXPECT_TRUE(found.empty()) << "the library reads a process-global memory budget:\n" << describe(found);
}

TEST(BudgetScan, NoBudgetAtNamespaceScope) {
  // A declaration at column 0 is at namespace scope in this codebase's layout (members and
  // locals are indented): a Budget there would be read by every call.
  const std::regex global(R"(^(static\s+|inline\s+|thread_local\s+|extern\s+|const\s+|constexpr\s+)*(vantage::)?Budget\s*[&*]?\s+\w+\s*[;={])");
  const std::regex thread_local_budget(R"(\bthread_local\b.*\bBudget\b)");
  auto found = scan(global);
  const auto more = scan(thread_local_budget);
  found.insert(found.end(), more.begin(), more.end());
  EXPECT_TRUE(found.empty()) << "a Budget kept outside the calls that take it:\n" << describe(found);
}

// The scan sees what it looks for: the patterns match the lines they are meant to catch.
TEST(BudgetScan, PatternsMatchWhatTheyForbid) {
  const std::regex old_api(R"(\b(time_budget_spent|check_time_budget)\b|([(,=!]|\breturn)\s*seconds_left\s*\()");
  EXPECT_TRUE(std::regex_search("  if (time_budget_spent()) break;", old_api));
  EXPECT_TRUE(std::regex_search("  x = std::max(1.0, seconds_left());", old_api));
  EXPECT_FALSE(std::regex_search("  x = std::max(1.0, budget.seconds_left());", old_api));
  EXPECT_FALSE(std::regex_search("  double seconds_left() const;", old_api));  // Budget's own member
  const std::regex global(R"(^(static\s+|inline\s+|thread_local\s+|extern\s+|const\s+|constexpr\s+)*(vantage::)?Budget\s*[&*]?\s+\w+\s*[;={])");
  EXPECT_TRUE(std::regex_search("Budget g_budget;", global));
  EXPECT_TRUE(std::regex_search("static Budget the_budget{};", global));
  EXPECT_FALSE(std::regex_search("  Budget budget;", global));
  EXPECT_FALSE(std::regex_search("Budget::Budget(double seconds) {", global));
  const std::regex memory(kOldMemoryApi);
  EXPECT_TRUE(std::regex_search("  if (bytes > memory_budget_bytes()) return;", memory));
  EXPECT_TRUE(std::regex_search("  set_memory_budget_bytes(0);", memory));
  EXPECT_TRUE(std::regex_search("  check_memory(w * h * 16.0, what);", memory));
  EXPECT_TRUE(std::regex_search("  return vantage::check_memory(bytes, what);", memory));
  EXPECT_FALSE(std::regex_search("  budget.check_memory(w * h * 16.0, what);", memory));
  EXPECT_FALSE(std::regex_search("  options.budget.check_memory(bytes, what);", memory));
  EXPECT_FALSE(std::regex_search("  void check_memory(double bytes, const std::string& what) const;", memory));
  EXPECT_FALSE(std::regex_search("void Budget::check_memory(double bytes, const std::string& what) const {", memory));
}

}  // namespace
