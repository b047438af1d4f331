#pragma once
// Runs the real vantage binary and captures its exit code, stdout and stderr.
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>

namespace vantage::testing {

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

/// `args` is appended to the binary path as-is (quote paths with spaces yourself).
inline CliRun run_cli(const std::string& args, const std::string& scratch_dir) {
  return run_shell(std::string(VANTAGE_CLI_PATH) + " " + args, scratch_dir);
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

}  // namespace vantage::testing
