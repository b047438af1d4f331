// vantage report: an HTML page over a directory of results (audits, optimisations, plans).
#include <cstdio>

#include <fmt/core.h>

#include "commands.hpp"
#include "vantage/report/html_report.hpp"

namespace vantage::cli {

void setup_report(CLI::App& app) {
  struct Options {
    std::string dir;
    std::string title = "vantage report";
  };
  auto opt = std::make_shared<Options>();
  auto* sub = app.add_subcommand("report", "Write DIR/index.html summarising every result under DIR");
  sub->add_option("dir", opt->dir, "Directory holding coverage.json / optimize.json / waypoints.json results")->required();
  sub->add_option("--title", opt->title, "Page title");
  sub->callback([opt]() {
    const std::size_t n = report::write_html_report(opt->dir, opt->title);
    fmt::print("wrote {}/index.html ({} results)\n", opt->dir, n);
  });
}

}  // namespace vantage::cli
