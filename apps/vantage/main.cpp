// vantage — occlusion-aware UAV camera coverage: audit, optimize, plan.
#include <fcntl.h>
#include <malloc.h>
#include <unistd.h>
#include <CLI/CLI.hpp>

#include <cstdio>
#include <exception>
#include <filesystem>
#include <memory>
#include <new>
#include <string>

#include "commands.hpp"
#include "mission_file.hpp"
#include "options.hpp"
#include "parameter_flags.hpp"
#include "vantage/core/budget.hpp"
#include "vantage/core/error.hpp"
#include "vantage/core/isolated.hpp"
#include "vantage/coverage/mpi_world.hpp"
#include "vantage/io/dem.hpp"
#include "vantage/report/heatmap.hpp"

namespace {
// The last error line, for the MPI ranks' verdict.
std::string last_error;

// Every error is one line of printable text, whatever the input echoed into it; the parameters
// a library error names are shown as this CLI's flags.
int fail(const std::string& message, int code) {
  last_error = vantage::printable_excerpt(vantage::cli::with_cli_flags(message), 400);
  std::fprintf(stderr, "vantage: error: %s\n", last_error.c_str());
  return code;
}

bool has_argument(int argc, char** argv, const std::string& arg) {
  for (int k = 1; k < argc; ++k)
    if (argv[k] == arg) return true;
  return false;
}

// The subcommand named on the command line (the first argument that is one), or "".
std::string subcommand_name(CLI::App& app, int argc, char** argv) {
  for (int k = 1; k < argc; ++k)
    for (const CLI::App* sub : app.get_subcommands({}))
      if (sub->get_name() == argv[k]) return argv[k];
  return "";
}

// Ranks other than 0 print nothing: rank 0 prints every line once (a worker's error as "rank K: …").
void silence_output() {
  const int null = ::open("/dev/null", O_WRONLY);
  if (null < 0) return;
  std::fflush(stdout);
  ::dup2(null, 1);
  ::dup2(null, 2);
  ::close(null);
}

// Started by mpirun (or with --mpi): the MPI world, or an error line when this vantage has no MPI
// (printed by the first rank only, so that K ranks print one line).
std::unique_ptr<vantage::coverage::MpiWorld> start_mpi(int& argc, char**& argv, int& code) {
  code = 0;
  if (!vantage::coverage::launched_by_mpi() && !has_argument(argc, argv, "--mpi")) return nullptr;
  try {
    return vantage::coverage::MpiWorld::start(argc, argv);
  } catch (const vantage::Error& e) {
    const char* rank = std::getenv("OMPI_COMM_WORLD_RANK");
    if (!rank) rank = std::getenv("PMI_RANK");
    if (rank && std::string(rank) != "0") silence_output();
    code = fail(e.what(), e.exit_code());
    return nullptr;
  }
}
void require_non_negative_seeds(CLI::App& app) {
  for (CLI::Option* o : app.get_options())
    if (o->check_lname("seed")) o->check(CLI::NonNegativeNumber);
  for (CLI::App* sub : app.get_subcommands({})) require_non_negative_seeds(*sub);
}
}  // namespace

// Parses the command line and runs the subcommand; returns the exit code (an error printed).
int run_command(int argc, char** argv) {
  bool mpi_flag = false;  // read before parsing (start_mpi); declared so that parsing accepts it
  CLI::App app{
      "vantage: what does the camera really see from these waypoints?\n"
      "Ray-traced, occlusion-aware coverage audit, altitude optimisation and planning."};
  app.require_subcommand(1);
  // Missions as files: a TOML/INI file whose [audit], [optimize] … sections hold the options.
  app.set_config("--config", "", "TOML/INI mission file: a [subcommand] section of option = value lines");
  vantage::cli::setup_mesh(app);
  app.set_version_flag("--version", "vantage 0.1.0");
  app.add_flag("--mpi", mpi_flag, "Start MPI even when no launcher set its environment (mpirun is detected without it)");
  vantage::cli::setup_audit(app);
  vantage::cli::setup_batch(app);
  vantage::cli::setup_optimize(app);
  vantage::cli::setup_bench(app);
  vantage::cli::setup_report(app);
  vantage::cli::setup_paper(app);
  vantage::cli::setup_plan(app);
  // Seeds are unsigned: CLI11 would wrap --seed -1 to 2^64 - 1 without a word.
  require_non_negative_seeds(app);
  // Third-party libraries print nothing: their messages come back as our one-line errors.
  vantage::io::quiet_gdal();
  vantage::report::quiet_opencv();
  try {
    if (const auto* world = vantage::cli::mpi_world(); world && world->size() > 1) {
      const std::string sub = subcommand_name(app, argc, argv);
      if (!sub.empty() && sub != "audit")
        vantage::throw_usage_error("only `vantage audit` runs on several MPI ranks; run `vantage " + sub + "` as one process");
    }
    if (const std::string mission = vantage::cli::mission_file_argument(argc, argv); !mission.empty())
      vantage::cli::check_mission_file(app, mission);
    app.parse(argc, argv);
    // One line for every command whose best-so-far loop (set cover, 2-opt, SOM, the optimizer …) ran out.
    if (const vantage::Budget& budget = vantage::cli::run_budget(); budget.stopped())
      std::fprintf(stderr, "vantage: warning: stopped at --max-seconds %g: the results are the best found so far\n",
                   budget.seconds());
    return vantage::cli::requested_exit_code();
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);  // --help, --version
    // One line, like every other error; usage errors exit 1.
    return fail(std::string(e.what()) + " (see --help)", 1);
  } catch (const vantage::Error& e) {
    return fail(e.what(), e.exit_code());
  } catch (const std::bad_alloc&) {
    return fail("out of memory (--max-memory is " + vantage::size_text(double(vantage::cli::run_budget().memory_bytes())) +
                    "); use a coarser --resolution or a smaller input",
                2);
  } catch (const std::filesystem::filesystem_error& e) {
    const std::string file = e.path1().empty() ? "" : e.path1().string() + ": ";
    return fail(file + e.code().message(), 2);
  } catch (const std::exception& e) {
    // A reader that let a library's exception through (nlohmann's "[json.exception.…] "): keep the gist.
    std::string what = e.what();
    if (const auto close = what.find("] "); what.rfind("[json.exception", 0) == 0 && close != std::string::npos)
      return fail("invalid JSON: " + what.substr(close + 2), 2);
    return fail("internal error: " + what, 2);
  }
  return 0;
}

int main(int argc, char** argv) {
  // Audits and optimizer probes allocate per-sample arrays of several MB per call. With glibc's
  // defaults those come from fresh mmap pages and go back to the OS on free, and on a VM each
  // first touch of a page costs microseconds: measured, 66 ms of page faults per 1M-sample
  // call against 2 ms with the memory kept in the heap. Keep it.
  mallopt(M_MMAP_THRESHOLD, 32 << 20);
  mallopt(M_TRIM_THRESHOLD, 1 << 30);
  int code = 0;
  const auto world = start_mpi(argc, argv, code);
  if (code != 0) return code;
  if (!world) return run_command(argc, argv);
  if (world->rank() != 0) silence_output();
  vantage::cli::set_mpi_world(world.get());
  code = run_command(argc, argv);
  // Every rank ends here: rank 0 tells each the verdict, so that all exit non-zero when one failed.
  std::string failed;
  const int verdict = world->finish(code, last_error, &failed);
  if (code == 0 && verdict != 0) fail(failed, verdict);
  vantage::cli::set_mpi_world(nullptr);
  return verdict;
}
