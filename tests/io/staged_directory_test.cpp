// The --out set is committed as a whole: a run killed between two renames leaves a journal, and
// the next run on the folder finishes the commit before it starts, so it sees one run's set.
#include "vantage/io/staged_directory.hpp"

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>

#include "support/cli.hpp"
#include "support/scenes.hpp"
#include "vantage/core/error.hpp"

namespace fs = std::filesystem;
using vantage::io::StagedDirectory;
using vantage::testing::slurp;

namespace {

// Writes `files` (name → text) through a StagedDirectory on `out` and commits them.
void run_set(const std::string& out, const std::map<std::string, std::string>& files) {
  StagedDirectory sd(out);
  for (const auto& [name, text] : files) std::ofstream(sd.path(name)) << text;
  sd.commit();
}

// The same in a child process that the commit hook kills after `renames` renames.
int killed_run(const std::string& out, const std::map<std::string, std::string>& files, int renames) {
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::setenv("VANTAGE_TEST_COMMIT_HOOK", ("kill:" + std::to_string(renames)).c_str(), 1);
    try {
      run_set(out, files);
    } catch (...) {
    }
    ::_exit(3);  // the hook did not fire
  }
  int status = 0;
  ::waitpid(pid, &status, 0);
  return WIFSIGNALED(status) ? WTERMSIG(status) : -WEXITSTATUS(status);
}

// Every non-hidden file of `dir`, name → content.
std::map<std::string, std::string> contents(const std::string& dir) {
  std::map<std::string, std::string> m;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.path().filename().string()[0] != '.') m[e.path().filename().string()] = slurp(e.path().string());
  return m;
}

// Hidden entries beside `out` (lock, journal, staging folders, temporaries).
int hidden_beside(const std::string& parent) {
  int n = 0;
  for (const auto& e : fs::directory_iterator(parent)) n += e.path().filename().string()[0] == '.' ? 1 : 0;
  return n;
}

}  // namespace

TEST(StagedDirectory, KilledCommitIsFinishedByTheNextRun) {
  const std::map<std::string, std::string> a{{"a.txt", "A"}, {"b.txt", "A"}, {"c.txt", "A"}};
  const std::map<std::string, std::string> b{{"a.txt", "B"}, {"b.txt", "B"}};  // no c.txt
  // Killed before the first rename, between the two, and after both (before the manifest).
  for (int renames = 0; renames <= 2; ++renames) {
    const std::string dir = vantage::testing::temp_dir("staged_kill_" + std::to_string(renames));
    const std::string out = dir + "/out";
    run_set(out, a);
    ASSERT_EQ(contents(out), a);
    ASSERT_EQ(killed_run(out, b, renames), SIGKILL) << renames;
    // What the crash left: renames files of B over A, the journal beside the lock.
    const auto left = contents(out);
    EXPECT_EQ(left.at("a.txt"), renames >= 1 ? "B" : "A") << renames;
    EXPECT_EQ(left.at("b.txt"), renames >= 2 ? "B" : "A") << renames;
    EXPECT_TRUE(fs::exists(dir + "/.out.commit")) << renames;
    {
      // The next run on the folder: before it writes anything, the folder is B's set, whole.
      StagedDirectory next(out);
      EXPECT_EQ(contents(out), b) << renames;
      EXPECT_EQ(slurp(out + "/.vantage-files"), "a.txt\nb.txt\n") << renames;
      EXPECT_FALSE(fs::exists(dir + "/.out.commit")) << renames;
    }
    // Nothing of either run is left beside the folder: no journal, lock or staging folder.
    EXPECT_EQ(hidden_beside(dir), 0) << renames;
    EXPECT_EQ(contents(out), b) << renames;
  }
}

TEST(StagedDirectory, ForeignJournalIsRefusedAndKept) {
  const std::string dir = vantage::testing::temp_dir("staged_foreign");
  std::ofstream(dir + "/.out.commit") << "not ours\n";
  try {
    StagedDirectory sd(dir + "/out");
    ADD_FAILURE() << "a foreign journal was accepted";
  } catch (const vantage::Error& e) {
    EXPECT_NE(std::string(e.what()).find("is not a vantage commit journal"), std::string::npos) << e.what();
  }
  EXPECT_EQ(slurp(dir + "/.out.commit"), "not ours\n");
  EXPECT_FALSE(fs::exists(dir + "/out"));
  EXPECT_FALSE(fs::exists(dir + "/.out.lock"));
}
