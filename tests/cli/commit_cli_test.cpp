// One --out, one run's set: two runs at once (one wins, the other fails at once naming the lock)
// and a run killed between two renames of its commit (the next run finishes it first).
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>
#include <string>
#include <thread>

#include "support/cli.hpp"
#include "support/scenes.hpp"

namespace fs = std::filesystem;
using vantage::testing::run_cli;
using vantage::testing::slurp;

namespace {

const std::string kCity = std::string(VANTAGE_SOURCE_DIR) + "/meshes/city_small.obj";
const std::string kCityWaypoints = std::string(VANTAGE_SOURCE_DIR) + "/meshes/city_small.waypoints.csv";

std::string audit_args(const std::string& out, int fov_deg, bool samples) {
  return "audit -q --mesh " + kCity + " --waypoints " + kCityWaypoints + " --resolution 4 --camera-fov " +
         std::to_string(fov_deg) + (samples ? " --samples-csv" : "") + " --out " + out;
}

// Starts the CLI with `env` (NAME=value, may be empty) in the background; returns its pid. The
// commit hook the env sets lives in the test library preloaded here, not in the shipped binary
// (ASan, when the build has it, must be told that its runtime need not come first).
pid_t start_cli(const std::string& args, const std::string& env, const std::string& log) {
  const std::string hooks = std::string("LD_PRELOAD=") + VANTAGE_TEST_HOOKS_PATH +
                            " ASAN_OPTIONS=${ASAN_OPTIONS:+$ASAN_OPTIONS:}verify_asan_link_order=0 ";
  const std::string cmd = (env.empty() ? "" : hooks + env + " ") + std::string("exec ") + VANTAGE_CLI_PATH + " " + args + " >" + log + " 2>&1";
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::execl("/bin/sh", "sh", "-c", cmd.c_str(), static_cast<char*>(nullptr));
    ::_exit(127);
  }
  return pid;
}

// Exit code, or -signal.
int wait_cli(pid_t pid) {
  int status = 0;
  ::waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -WTERMSIG(status);
}

double fov_of(const std::string& out) {
  std::ifstream in(out + "/coverage.json");
  return nlohmann::json::parse(in)["camera"]["fov_deg"].get<double>();
}

std::set<std::string> visible_files(const std::string& dir) {
  std::set<std::string> s;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.path().filename().string()[0] != '.') s.insert(e.path().filename().string());
  return s;
}

std::set<std::string> manifest(const std::string& out) {
  std::ifstream in(out + "/.vantage-files");
  std::set<std::string> s;
  for (std::string n; std::getline(in, n);) s.insert(n);
  return s;
}

}  // namespace

TEST(CommitCli, TwoRunsOnOneOutOneWinsTheOtherFailsAtOnce) {
  const std::string dir = vantage::testing::temp_dir("commit_concurrent");
  const std::string out = dir + "/out";
  // The winner holds its lock for 3 s before it commits (the test hook), so the loser surely meets it.
  const pid_t winner = start_cli(audit_args(out, 90, true), "VANTAGE_TEST_COMMIT_HOOK=pause:3000", dir + "/winner.log");
  // Its staging folder exists once it holds the lock.
  bool locked = false;
  for (int i = 0; i < 400 && !locked; ++i) {
    for (const auto& e : fs::directory_iterator(dir))
      locked = locked || e.path().filename().string().rfind(".out.staging-", 0) == 0;
    if (!locked) std::this_thread::sleep_for(std::chrono::milliseconds(25));
  }
  ASSERT_TRUE(locked) << slurp(dir + "/winner.log");
  const auto t0 = std::chrono::steady_clock::now();
  const auto loser = run_cli(audit_args(out, 60, false), dir);
  const double loser_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_EQ(loser.exit_code, 2) << loser.err;
  EXPECT_NE(loser.err.find("is in use by another vantage run (pid " + std::to_string(winner) + ")"), std::string::npos)
      << loser.err;
  EXPECT_LT(loser_s, 30.0);  // hang guard: it does not wait for the lock
  ASSERT_EQ(wait_cli(winner), 0) << slurp(dir + "/winner.log");
  // Every file is the winner's: its camera, its optional samples.csv, its manifest.
  EXPECT_DOUBLE_EQ(fov_of(out), 90.0);
  EXPECT_TRUE(fs::exists(out + "/samples.csv"));
  EXPECT_EQ(visible_files(out), manifest(out));
}

TEST(CommitCli, RunKilledMidCommitIsFinishedByTheNextRun) {
  const std::string dir = vantage::testing::temp_dir("commit_killed");
  const std::string out = dir + "/out";
  ASSERT_EQ(run_cli(audit_args(out, 90, true), dir).exit_code, 0);
  const std::string first_json = slurp(out + "/coverage.json");
  // The second run (60°, no samples.csv) dies after its first rename: a mix of two runs' files.
  const pid_t killed = start_cli(audit_args(out, 60, false), "VANTAGE_TEST_COMMIT_HOOK=kill:1", dir + "/killed.log");
  ASSERT_EQ(wait_cli(killed), -SIGKILL) << slurp(dir + "/killed.log");
  ASSERT_TRUE(fs::exists(dir + "/.out.commit"));
  EXPECT_TRUE(fs::exists(out + "/samples.csv"));  // the first run's, still there
  // Any next run on the folder finishes that commit before it starts, even one that then fails.
  const auto next = run_cli("audit -q --mesh " + dir + "/missing.obj --waypoints " + kCityWaypoints + " --out " + out, dir);
  EXPECT_EQ(next.exit_code, 2) << next.err;
  EXPECT_FALSE(fs::exists(dir + "/.out.commit"));
  EXPECT_DOUBLE_EQ(fov_of(out), 60.0);
  EXPECT_NE(slurp(out + "/coverage.json"), first_json);
  EXPECT_FALSE(fs::exists(out + "/samples.csv"));  // the killed run did not write one: the first run's is gone
  EXPECT_EQ(visible_files(out), manifest(out));
  for (const auto& e : fs::directory_iterator(dir)) {
    const std::string n = e.path().filename().string();
    EXPECT_TRUE(n[0] != '.' || n == ".stdout" || n == ".stderr") << n;  // no staging folder, lock or journal left
  }
}

// The hook is the tests' alone: the shipped binary, not preloaded, ignores the variable and commits.
TEST(CommitCli, TheShippedBinaryHasNoCommitHook) {
  const std::string dir = vantage::testing::temp_dir("commit_no_hook");
  const std::string out = dir + "/out";
  const auto r = vantage::testing::run_shell("VANTAGE_TEST_COMMIT_HOOK=kill:1 " + std::string(VANTAGE_CLI_PATH) + " " +
                                                 audit_args(out, 90, false),
                                             dir);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_DOUBLE_EQ(fov_of(out), 90.0);
  EXPECT_FALSE(fs::exists(dir + "/.out.commit"));
}
