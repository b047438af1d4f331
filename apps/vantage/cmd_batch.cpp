// vantage batch: many plans audited on one site, loaded (and its BVH built) once; a job array's
// shard of them; and the merge of the shards' summaries.
#include <fmt/core.h>

#include <algorithm>
#include <cctype>
#include <chrono>
#include <filesystem>
#include <map>
#include <memory>
#include <new>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "audit_options.hpp"
#include "batch_manifest.hpp"
#include "commands.hpp"
#include "fill_gaps_options.hpp"
#include "optimize_options.hpp"
#include "options.hpp"
#include "parameter_flags.hpp"
#include "vantage/core/clock.hpp"
#include "vantage/core/error.hpp"
#include "vantage/core/isolated.hpp"
#include "vantage/io/atomic_file.hpp"
#include "vantage/report/batch_summary.hpp"

namespace vantage::cli {
namespace {

namespace fs = std::filesystem;
using report::BatchResult;

struct BatchOptions {
  std::string manifest;
  std::string out;
  std::string merge;
  site::SiteInputs site;
  RunOptions run;  ///< --threads, --quiet, --max-memory for every row (--out is the batch's)
  std::string shard;
  std::optional<int> shard_count;
  std::vector<std::string> defaults;  ///< audit options after the batch's own, for every row
};

// An option given on a command line: its name and its tokens (the name first).
struct Given {
  std::string name;
  std::vector<std::string> tokens;
};

// The commands a row may run.
const std::vector<std::string>& row_commands() {
  static const std::vector<std::string> k = {"audit", "optimize", "fill-gaps"};
  return k;
}

// The parser of one row's command, bound to that command's options (CLI11 keeps pointers into both).
struct RowParser {
  std::string command;
  AuditOptions audit;
  OptimizeOptions optimize;
  FillGapsOptions fill;
  CLI::App app{"batch row"};
  explicit RowParser(const std::string& c) : command(c) {
    if (c == "audit") add_audit_options(&app, audit, false);
    else if (c == "optimize") add_optimize_options(&app, optimize, false);
    else if (c == "fill-gaps") add_fill_gaps_options(&app, fill, false);
    else throw_usage_error(fmt::format("command \"{}\": vantage batch runs audit, optimize and fill-gaps rows", c));
  }
  const CLI::Option* option(const std::string& name) const { return app.get_option_no_throw("--" + name); }
  // After parsing: the batch's run options, then the command on the loaded site.
  CommandOutcome run(const RunOptions& batch, const site::Site& site) {
    const auto with = [&](RunOptions& r) { r.threads = batch.threads, r.max_memory = batch.max_memory, r.quiet = true; };
    if (command == "audit") return with(audit.run), audit.batch_row = true, run_audit_on(audit, site);
    if (command == "optimize") return with(optimize.run), optimize.batch_row = true, run_optimize_on(optimize, site);
    return with(fill.run), fill.batch_row = true, run_fill_gaps_on(fill, site);
  }
};

// The first of `parsers` that has option `name`, or nullptr.
const CLI::Option* any_option(const std::vector<const RowParser*>& parsers, const std::string& name) {
  for (const RowParser* p : parsers)
    if (const CLI::Option* o = p->option(name)) return o;
  return nullptr;
}

// Columns that are not a row's audit options: the batch gives them once.
const std::set<std::string>& batch_level_columns() {
  static const std::set<std::string> k = {"out", "threads", "quiet", "max-memory", "config"};
  return k;
}

std::set<std::string> site_option_names() {
  CLI::App app;
  site::SiteInputs in;
  add_site_options(&app, in);
  std::set<std::string> names;
  for (const CLI::Option* o : app.get_options())
    if (!o->get_lnames().empty()) names.insert(o->get_lnames().front());
  return names;
}

// Options whose values are files: relative paths in the manifest are relative to its folder.
bool is_path_option(const std::string& name) {
  static const std::set<std::string> k = {"plan", "waypoints", "photos", "gcps", "out-plan"};
  return k.count(name) > 0;
}

std::string column_option(std::string column) {
  std::replace(column.begin(), column.end(), '_', '-');
  return column;
}

// How many values CLI11 takes after one occurrence of `opt` (App::_parse_arg): a vector option
// without extra arguments takes one value per occurrence.
int values_per_occurrence(const CLI::Option& opt) {
  const int max_items = opt.get_items_expected_max();
  if (max_items >= CLI::detail::expected_max_vector_size / 16 && !opt.get_allow_extra_args()) return opt.get_type_size_max();
  return max_items;
}

// Splits the audit options given after the batch's into one group per option, so that a
// manifest column of the same name replaces the group. An option takes the tokens after it
// up to its item count (flags none) or the next option.
std::vector<Given> group_defaults(const std::vector<std::string>& tokens, const std::vector<const RowParser*>& parsers) {
  std::vector<Given> groups;
  for (std::size_t i = 0; i < tokens.size();) {
    const std::string& t = tokens[i];
    if (t.rfind("--", 0) != 0) throw_usage_error(fmt::format("batch: \"{}\" is not an option of the rows' commands", t));
    const std::string name = t.substr(2, t.find('=') - 2);
    const CLI::Option* opt = any_option(parsers, name);
    if (!opt)
      throw_usage_error(fmt::format("batch: {} is not an option of vantage audit (or of the rows' optimize, fill-gaps)", t));
    Given g{name, {t}};
    ++i;
    if (t.find('=') == std::string::npos && opt->get_items_expected_max() > 0) {
      const int max_items = values_per_occurrence(*opt);
      while (i < tokens.size() && tokens[i].rfind("--", 0) != 0 && static_cast<int>(g.tokens.size()) - 1 < max_items)
        g.tokens.push_back(tokens[i++]);
    }
    groups.push_back(std::move(g));
  }
  return groups;
}

// Checks the manifest's columns against vantage audit's options before any row runs.
void check_columns(const BatchManifest& m, const std::vector<const RowParser*>& parsers) {
  const std::set<std::string> site = site_option_names();
  for (const std::string& c : m.columns) {
    const std::string name = column_option(c);
    if (c == "id" || c == "command" || name == "resolution") continue;
    if (batch_level_columns().count(name) || site.count(name))
      throw_usage_error(
          fmt::format("{}: column \"{}\" is a site or run option: give it once on the vantage batch command line", m.path, c));
    if (!any_option(parsers, name))
      throw_usage_error(
          fmt::format("{}: column \"{}\" is not an option of vantage audit (or of the rows' optimize, fill-gaps; "
                      "columns: id, command, resolution and options such as plan, waypoints, camera_fov, cameras)",
                      m.path, c));
  }
}

bool truth(const std::string& column, std::string v) {
  for (char& c : v) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (v == "true" || v == "yes" || v == "1" || v == "on") return true;
  if (v == "false" || v == "no" || v == "0" || v == "off") return false;
  throw_usage_error(fmt::format("column \"{}\": \"{}\" is not true or false", column, v));
}

std::vector<std::string> split_words(const std::string& s) {
  std::vector<std::string> words;
  std::size_t i = 0;
  while ((i = s.find_first_not_of(" \t", i)) != std::string::npos) {
    const std::size_t e = s.find_first_of(" \t", i);
    words.push_back(s.substr(i, e - i));
    i = e;
  }
  return words;
}

// The row's audit command line: the batch's defaults with the row's columns in their place.
std::vector<std::string> row_tokens(const BatchRow& row, const std::vector<Given>& defaults, const RowParser& parser,
                                    const std::string& manifest_dir) {
  std::vector<Given> groups;
  std::set<std::string> named;
  for (const auto& [column, value] : row.cells) {
    const std::string name = column_option(column);
    if (column == "command" || name == "resolution") continue;
    named.insert(name);
    const CLI::Option* opt = parser.option(name);
    if (!opt)
      throw_usage_error(fmt::format("column \"{}\" is not an option of vantage {}", column,
                                    parser.command == "fill-gaps" ? "plan fill-gaps" : parser.command));
    if (opt->get_items_expected_max() == 0) {  // a flag
      if (truth(column, value)) groups.push_back({name, {"--" + name}});
      continue;
    }
    Given g{name, {"--" + name}};
    if (opt->get_items_expected_max() >= CLI::detail::expected_max_vector_size / 16) {  // repeatable: one per word
      g.tokens.clear();
      for (auto& w : split_words(value)) g.tokens.insert(g.tokens.end(), {"--" + name, w});
    } else if (is_path_option(name) && fs::path(value).is_relative() && !manifest_dir.empty())
      g.tokens.push_back((fs::path(manifest_dir) / value).lexically_normal().string());
    else if (values_per_occurrence(*opt) > 1)
      for (auto& w : split_words(value)) g.tokens.push_back(w);
    else g.tokens.push_back(value);
    groups.push_back(std::move(g));
  }
  std::vector<std::string> tokens;
  // A default applies to the rows whose command has the option (--cameras is not optimize's).
  for (const auto& g : defaults)
    if (!named.count(g.name) && parser.option(g.name)) tokens.insert(tokens.end(), g.tokens.begin(), g.tokens.end());
  for (const auto& g : groups) tokens.insert(tokens.end(), g.tokens.begin(), g.tokens.end());
  return tokens;
}

// The row's `resolution` (the batch's --resolution when it has none).
std::optional<double> row_resolution(const BatchRow& row, const std::optional<double>& batch) {
  for (const auto& [column, value] : row.cells)
    if (column_option(column) == "resolution") {
      std::size_t used = 0;
      double r = 0.0;
      try {
        r = std::stod(value, &used);
      } catch (const std::exception&) {
      }
      if (used != value.size() || !(r > 0.0))
        throw_usage_error(fmt::format("column \"resolution\": \"{}\" is not a positive number of metres", value));
      return r;
    }
  return batch;
}

std::string row_command(const BatchRow& row) {
  for (const auto& [column, value] : row.cells)
    if (column == "command") return value;
  return "audit";
}

// The one line of a failed row, as `vantage audit` would print it.
std::string error_line(const std::string& what) { return printable_excerpt(with_cli_flags(what), 400); }

// One row's audit on the loaded site; its outcome or its error line.
BatchResult run_row(const BatchOptions& b, const BatchRow& row, const std::vector<std::string>& defaults_tokens,
                    const site::Site& site) {
  BatchResult r;
  r.row = row.index, r.id = row.id, r.command = row_command(row);
  const auto started = std::chrono::steady_clock::now();
  try {
    RowParser parser(r.command);
    const std::string dir = fs::path(b.manifest).parent_path().string();
    std::vector<std::string> tokens = row_tokens(row, group_defaults(defaults_tokens, {&parser}), parser, dir);
    tokens.insert(tokens.begin(), {"--out", (fs::path(b.out) / row.id).string()});
    std::reverse(tokens.begin(), tokens.end());  // CLI11 parses a vector from its back
    parser.app.parse(tokens);
    const CommandOutcome a = parser.run(b.run, site);
    r.ok = true;
    r.coverage = a.coverage, r.covered_area_m2 = a.covered_area_m2, r.holes = a.holes;
    r.unsafe_legs = a.unsafe_legs, r.gsd_p95_cm = a.gsd_p95_cm;
  } catch (const CLI::ParseError& e) {
    r.message = error_line(std::string(e.what()) +
                           fmt::format(" (see vantage {} --help)", r.command == "fill-gaps" ? "plan fill-gaps" : r.command));
  } catch (const Error& e) {
    r.message = error_line(e.what());
  } catch (const std::bad_alloc&) {
    r.message = "out of memory: use a coarser resolution or a smaller plan";
  } catch (const std::exception& e) {
    r.message = error_line(e.what());
  }
  r.seconds = seconds_since(started);
  return r;
}

// A row that could not run, with its one-line message.
BatchResult failed_row(const BatchRow& row, const std::string& message) {
  BatchResult r;
  r.row = row.index, r.id = row.id, r.command = row_command(row), r.message = message;
  return r;
}

void print_row(const BatchResult& r, std::size_t done, std::size_t total, bool quiet) {
  if (quiet) return;
  if (r.ok)
    fmt::print("[{}/{}] {}: {}{:.2f} % covered{}{} ({:.2f} s)\n", done, total, r.id, r.command == "audit" ? "" : r.command + ", ",
               100.0 * r.coverage, r.holes ? fmt::format(", {} holes", *r.holes) : "",
               r.unsafe_legs ? fmt::format(", {} unsafe legs", *r.unsafe_legs) : "", r.seconds);
  else fmt::print("[{}/{}] {}: error: {}\n", done, total, r.id, r.message);
  std::fflush(stdout);
}

void run_merge(const BatchOptions& b) {
  if (!b.manifest.empty() || !b.out.empty()) throw_usage_error("--merge DIR takes no MANIFEST and no --out");
  const report::MergedSummary m = report::merge_batch_summaries(b.merge);
  fmt::print("merged {} shards: {} rows, {} failed; wrote {}/summary.csv, summary.json\n", m.shards, m.rows, m.failed, b.merge);
  if (m.failed > 0) set_exit_code(m.failed == m.rows ? 2 : 3);
}

// The rows of this shard, grouped by resolution (a site per resolution, loaded once), in manifest order within.
std::map<std::optional<double>, std::vector<const BatchRow*>> rows_by_site(const BatchOptions& b, const BatchManifest& m,
                                                                           const Shard& shard, std::vector<BatchResult>& failed) {
  std::map<std::optional<double>, std::vector<const BatchRow*>> groups;
  for (const BatchRow& row : m.rows) {
    if (!shard.runs(row.index)) continue;
    try {
      groups[row_resolution(row, b.site.resolution_m)].push_back(&row);
    } catch (const Error& e) {
      failed.push_back(failed_row(row, error_line(e.what())));
    }
  }
  return groups;
}

// The defaults and the columns checked against the parsers of the commands the rows name, before
// any row runs (a row naming another command fails alone).
void check_options(const BatchOptions& b, const BatchManifest& m) {
  std::vector<std::unique_ptr<RowParser>> owned;
  std::vector<const RowParser*> parsers;
  std::set<std::string> used{"audit"};
  for (const auto& row : m.rows) used.insert(row_command(row));
  for (const auto& c : row_commands())
    if (used.count(c)) owned.push_back(std::make_unique<RowParser>(c)), parsers.push_back(owned.back().get());
  group_defaults(b.defaults, parsers);
  check_columns(m, parsers);
}

// summary.csv/json (or the shard's) in manifest order; returns the summary's file stem.
std::string write_summary(const BatchOptions& b, const BatchManifest& m, const Shard& shard, std::vector<BatchResult>& results) {
  std::sort(results.begin(), results.end(), [](const BatchResult& x, const BatchResult& y) { return x.row < y.row; });
  report::BatchSummaryInfo info;
  info.manifest = m.path, info.manifest_sha256 = m.sha256, info.manifest_rows = m.rows.size();
  info.sharded = shard.sharded(), info.shard = shard.k, info.shards = shard.n, info.shard_source = shard.source;
  report::write_batch_summary(b.out, info, results);
  return report::summary_stem(info);
}

void run_batch(const BatchOptions& in) {
  BatchOptions b = in;
  if (!b.merge.empty()) return run_merge(b);
  if (b.manifest.empty()) throw_usage_error("vantage batch needs a MANIFEST (or --merge DIR)");
  if (b.out.empty()) throw_usage_error("--out is required: the folder of the rows' results and the summary");
  b.run.out = b.out;
  b.run.validate();
  const Shard shard = resolve_shard(b.shard, b.shard_count);
  const BatchManifest m = read_batch_manifest(b.manifest);
  check_options(b, m);
  std::size_t mine = 0;
  for (const auto& row : m.rows) mine += shard.runs(row.index) ? 1 : 0;
  if (!b.run.quiet)
    fmt::print("batch: {} rows in {}{}\n", m.rows.size(), m.path,
               shard.sharded() ? fmt::format(", shard {} of {} ({}): {} rows", shard.k, shard.n, shard.source, mine) : "");
  io::ensure_directory(b.out);
  std::vector<BatchResult> results;
  const auto groups = rows_by_site(b, m, shard, results);
  for (const auto& r : results) print_row(r, results.size(), mine, b.run.quiet);
  for (const auto& [resolution, rows] : groups) {
    site::SiteInputs inputs = b.site;
    inputs.resolution_m = resolution;
    const WorkerRun loading(b.run);  // the threads and the --max-memory budget the site is loaded under
    inputs.budget = loading.budget;
    std::optional<site::Site> site;
    try {
      site.emplace(site::load_site(inputs));
    } catch (const Error& e) {  // this resolution's rows fail with the site's message; the others still run
      for (const BatchRow* row : rows) {
        results.push_back(failed_row(*row, error_line(e.what())));
        print_row(results.back(), results.size(), mine, b.run.quiet);
      }
      continue;
    }
    if (!b.run.quiet) print_site(*site, false);
    for (const BatchRow* row : rows) {
      results.push_back(run_row(b, *row, b.defaults, *site));
      print_row(results.back(), results.size(), mine, b.run.quiet);
    }
  }
  const std::string stem = write_summary(b, m, shard, results);
  const auto failed = static_cast<std::size_t>(std::count_if(results.begin(), results.end(), [](auto& r) { return !r.ok; }));
  fmt::print("batch: {} of {} rows succeeded; wrote {}/{}.csv, {}.json\n", results.size() - failed, results.size(), b.out, stem,
             stem);
  if (failed > 0 && failed == results.size())
    throw Error(ErrorCategory::kInput, fmt::format("no row of {} could run (see {}/{}.csv)", m.path, b.out, stem));
  if (failed > 0) set_exit_code(3);
}

}  // namespace

void setup_batch(CLI::App& app) {
  auto o = std::make_shared<BatchOptions>();
  auto* sub = app.add_subcommand("batch",
                                 "Run many plans on one site, loaded once: a CSV manifest id,plan,… whose other columns are "
                                 "options of the row's command (audit, optimize, fill-gaps); those commands' options given after "
                                 "these apply to every row");
  sub->add_option("manifest", o->manifest,
                  "CSV manifest: a header naming id and the columns (command, plan or waypoints, resolution, and options "
                  "such as camera_fov, cameras, target), a row per plan");
  sub->add_option("--out", o->out, "Output folder: DIR/<id>/ holds each row's audit files, DIR/summary.csv its summary");
  add_site_options(sub, o->site);
  sub->add_option("--threads", o->run.threads, "Worker threads (default 0 = all cores)");
  sub->add_flag("-q,--quiet", o->run.quiet, "Print only the summary line");
  sub->add_option("--max-memory", o->run.max_memory, "Memory budget of each row, e.g. 500M or 4G (default: 3/4 of physical RAM)");
  sub->add_option("--shard", o->shard, "Run the rows whose index mod N is K (K/N, K from 0), writing summary-K-of-N.csv");
  sub->add_option("--shard-count", o->shard_count, "The job array's size N with AWS_BATCH_JOB_ARRAY_INDEX (AWS exports no size)");
  sub->add_option("--merge", o->merge,
                  "Merge the shard summaries in this folder into summary.csv, checking every row is there once");
  sub->allow_extras();
  sub->footer(
      "Exit codes: 0 every row succeeded, 3 some rows failed (status=error in the summary), 2 none could run, 1 usage.\n"
      "Under Slurm (--array) or AWS Batch array jobs the shard is taken from SLURM_ARRAY_TASK_ID/_COUNT (or _MIN/_MAX)\n"
      "and AWS_BATCH_JOB_ARRAY_INDEX with --shard-count; docs/batch.md and docs/cluster.md.");
  sub->callback([o, sub]() {
    o->defaults = sub->remaining();
    run_batch(*o);
  });
}

}  // namespace vantage::cli
