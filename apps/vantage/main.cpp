// vantage — occlusion-aware UAV camera coverage: audit, optimize, plan.
#include <CLI/CLI.hpp>
#include <malloc.h>

#include <cstdio>
#include <exception>
#include <filesystem>
#include <new>
#include <string>

#include "commands.hpp"
#include "mission_file.hpp"
#include "vantage/core/budget.hpp"
#include "vantage/core/error.hpp"
#include "vantage/core/isolated.hpp"
#include "vantage/io/dem.hpp"
#include "vantage/report/heatmap.hpp"

namespace {
// Every error is one line of printable text, whatever the input echoed into it.
int fail(const std::string& message, int code) {
  std::fprintf(stderr, "vantage: error: %s\n", vantage::printable_excerpt(message, 400).c_str());
  return code;
}
void require_non_negative_seeds(CLI::App& app) {
  for (CLI::Option* o : app.get_options())
    if (o->check_lname("seed")) o->check(CLI::NonNegativeNumber);
  for (CLI::App* sub : app.get_subcommands({})) require_non_negative_seeds(*sub);
}
}  // namespace

int main(int argc, char** argv) {
  // Audits and optimizer probes allocate per-sample arrays of several MB per call. With glibc's
  // defaults those come from fresh mmap pages and go back to the OS on free, and on a VM each
  // first touch of a page costs microseconds: measured, 66 ms of page faults per 1M-sample
  // call against 2 ms with the memory kept in the heap. Keep it.
  mallopt(M_MMAP_THRESHOLD, 32 << 20);
  mallopt(M_TRIM_THRESHOLD, 1 << 30);
  CLI::App app{"vantage: what does the camera really see from these waypoints?\n"
               "Ray-traced, occlusion-aware coverage audit, altitude optimisation and planning."};
  app.require_subcommand(1);
  // Missions as files: a TOML/INI file whose [audit], [optimize] … sections hold the options.
  app.set_config("--config", "", "TOML/INI mission file: a [subcommand] section of option = value lines");
  vantage::cli::setup_mesh(app);
  app.set_version_flag("--version", "vantage 0.1.0");
  vantage::cli::setup_audit(app);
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
    if (const std::string mission = vantage::cli::mission_file_argument(argc, argv); !mission.empty())
      vantage::cli::check_mission_file(app, mission);
    app.parse(argc, argv);
    // One line for every command whose best-so-far loop (set cover, 2-opt, SOM, the optimizer …) ran out.
    if (vantage::time_budget_stopped())
      std::fprintf(stderr, "vantage: warning: stopped at --max-seconds %g: the results are the best found so far\n",
                   vantage::time_budget_seconds());
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);  // --help, --version
    // One line, like every other error; usage errors exit 1.
    return fail(std::string(e.what()) + " (see --help)", 1);
  } catch (const vantage::Error& e) {
    return fail(e.what(), e.exit_code());
  } catch (const std::bad_alloc&) {
    return fail("out of memory (--max-memory is " + vantage::size_text(double(vantage::memory_budget_bytes())) +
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
