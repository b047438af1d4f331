#pragma once
// Runs the real vantage binary and captures its exit code, stdout and stderr.
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>

#include "support/scenes.hpp"

namespace vantage::testing {

/// The bundled sample city (meshes/) and its 16-waypoint plan, the inputs of most CLI tests.
inline const std::string kSampleCity = std::string(VANTAGE_SOURCE_DIR) + "/meshes/city_small.obj";
inline const std::string kSampleCityPlan = std::string(VANTAGE_SOURCE_DIR) + "/meshes/city_small.waypoints.csv";

struct CliRun {
  int exit_code = -1;
  std::string out, err;
};

inline std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

/// Runs a shell command line (e.g. mpirun … vantage …) with stdout and stderr captured.
inline CliRun run_shell(const std::string& command_line, const std::string& scratch_dir) {
  const std::string out = scratch_dir + "/.stdout", err = scratch_dir + "/.stderr";
  const std::string cmd = command_line + " >" + out + " 2>" + err;
  const int status = std::system(cmd.c_str());
  CliRun r;
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = slurp(out);
  r.err = slurp(err);
  return r;
}

/// `args` is appended to the binary path as-is (quote paths with spaces yourself). The run's
/// working directory is the test's, or `cwd` when given.
inline CliRun run_cli(const std::string& args, const std::string& scratch_dir, const std::string& cwd = "") {
  return run_shell((cwd.empty() ? "" : "cd '" + cwd + "' && ") + std::string(VANTAGE_CLI_PATH) + " " + args, scratch_dir);
}

struct MeasuredRun {
  int exit_code = -1;
  double peak_mb = 0.0;  ///< largest resident size among the run's processes
};

/// Runs the CLI (output discarded) and measures its peak resident memory: fork + exec through sh,
/// then wait4, whose rusage covers the child and every descendant it waited for.
inline MeasuredRun run_measured(const std::string& args) {
  const std::string cmd = std::string(VANTAGE_CLI_PATH) + " " + args + " >/dev/null 2>&1";
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::execl("/bin/sh", "sh", "-c", cmd.c_str(), static_cast<char*>(nullptr));
    ::_exit(127);
  }
  int status = 0;
  rusage ru{};
  ::wait4(pid, &status, 0, &ru);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, static_cast<double>(ru.ru_maxrss) / 1024.0};
}

/// A folder of CLI runs made once per build of the CLI and shared by every test that asks for
/// `name` (ctest runs each test in its own process): `make` fills a private folder, which is
/// renamed into place when it returns, so concurrent tests either win the rename or use the
/// winner's folder. Returns the shared folder.
inline std::string shared_runs(const std::string& name, const std::function<void(const std::string&)>& make) {
  namespace fs = std::filesystem;
  const auto stamp = fs::last_write_time(VANTAGE_CLI_PATH).time_since_epoch().count();
  const fs::path shared = fs::temp_directory_path() / ("vantage_test_" + name + "_" + std::to_string(static_cast<unsigned long long>(stamp)));
  if (fs::exists(shared / "done")) return shared.string();
  const std::string mine = temp_dir(name + "_build");
  make(mine);
  std::ofstream(mine + "/done") << "ok\n";
  std::error_code ec;
  fs::rename(mine, shared, ec);
  if (ec) fs::remove_all(mine, ec);  // another test got there first
  return shared.string();
}

}  // namespace vantage::testing
