// Reading the batch manifest (CSV) and choosing a job array's shard of it.
#include "batch_manifest.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <cctype>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string_view>

#include "vantage/core/error.hpp"
#include "vantage/core/sha256.hpp"
#include "vantage/report/batch_summary.hpp"

namespace vantage::cli {
namespace {

// A manifest lists plans, one line each: far below this. The bound keeps a wrong file (a mesh
// given as the manifest) from being read into memory whole.
constexpr std::uintmax_t kMaxManifestBytes = 64ull << 20;

[[noreturn]] void fail(const std::string& path, int line, const std::string& what) {
  throw Error(ErrorCategory::kInput, fmt::format("{}:{}: {}", path, line, what));
}

// One CSV record from `text` at `pos` (RFC 4180: quoted fields, "" inside quotes; CRLF or LF).
// `line` is the record's first line and advances past it.
std::vector<std::string> read_record(const std::string& text, std::size_t& pos, int& line, const std::string& path) {
  std::vector<std::string> fields(1);
  const int first = line;
  bool quoted = false, was_quoted = false;
  while (pos < text.size()) {
    const char c = text[pos++];
    if (quoted) {
      if (c == '"' && pos < text.size() && text[pos] == '"') fields.back() += '"', ++pos;
      else if (c == '"') quoted = false;
      else {
        if (c == '\n') ++line;
        fields.back() += c;
      }
      continue;
    }
    if (c == '"' && fields.back().empty() && !was_quoted) quoted = was_quoted = true;
    else if (c == '"') fail(path, line, fmt::format("field {}: a quote inside an unquoted field", fields.size()));
    else if (c == ',') fields.emplace_back(), was_quoted = false;
    else if (c == '\n') {
      ++line;
      break;
    } else if (c == '\r' && pos < text.size() && text[pos] == '\n') continue;
    else if (was_quoted) fail(path, line, fmt::format("field {}: text after the closing quote", fields.size()));
    else fields.back() += c;
  }
  if (quoted) fail(path, first, "a quoted field is not closed");
  return fields;
}

std::string trim(std::string s) {
  const auto b = s.find_first_not_of(" \t");
  if (b == std::string::npos) return "";
  return s.substr(b, s.find_last_not_of(" \t") - b + 1);
}

bool safe_char(char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.'; }

void check_id(const std::string& id, const std::string& path, int line) {
  if (id.empty()) fail(path, line, "field \"id\" is empty");
  if (id.size() > 200 || id[0] == '.' || !std::all_of(id.begin(), id.end(), safe_char))
    fail(path, line,
         fmt::format("id \"{}\" cannot name a folder: use letters, digits, '.', '_' and '-', not starting with '.'", id));
  if (report::is_summary_file_name(id)) fail(path, line, fmt::format("id \"{}\" is the name of a summary file", id));
}

std::string read_text(const std::string& path) {
  std::error_code ec;
  const auto size = std::filesystem::file_size(path, ec);
  if (ec || std::filesystem::is_directory(path)) throw Error(ErrorCategory::kInput, path + ": cannot read the manifest");
  if (size > kMaxManifestBytes)
    throw Error(ErrorCategory::kInput,
                fmt::format("{}: {} bytes is not a manifest (a CSV of plans, at most 64 MiB)", path, size));
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  if (!in && !in.eof()) throw Error(ErrorCategory::kInput, path + ": cannot read the manifest");
  std::string text = s.str();
  if (text.rfind("\xEF\xBB\xBF", 0) == 0) text.erase(0, 3);
  if (text.find('\0') != std::string::npos) throw Error(ErrorCategory::kInput, path + ": binary data, not a CSV manifest");
  return text;
}

// A whole number of 1-9 digits at the start of `s` (advanced past it), or nullopt.
std::optional<long> leading_number(std::string_view& s) {
  std::size_t n = 0;
  while (n < s.size() && n < 10 && std::isdigit(static_cast<unsigned char>(s[n]))) ++n;
  if (n == 0 || n > 9) return std::nullopt;
  const long v = std::stol(std::string(s.substr(0, n)));
  s.remove_prefix(n);
  return v;
}

bool blank(const std::vector<std::string>& fields) { return fields.size() == 1 && trim(fields[0]).empty(); }

}  // namespace

BatchManifest read_batch_manifest(const std::string& path) {
  BatchManifest m;
  m.path = path;
  const std::string text = read_text(path);
  m.sha256 = sha256_hex(text);
  std::size_t pos = 0;
  int line = 1;
  std::vector<std::string> header;
  while (pos < text.size() && blank(header = read_record(text, pos, line, path))) {
  }
  if (header.empty() || blank(header))
    throw Error(ErrorCategory::kInput, path + ": empty manifest (a header `id,plan,…` and a row per plan)");
  std::set<std::string> seen;
  std::size_t id_column = header.size();
  for (std::size_t c = 0; c < header.size(); ++c) {
    std::string name = trim(header[c]);
    if (name.empty()) fail(path, 1, fmt::format("column {} of the header has no name", c + 1));
    if (!seen.insert(name).second) fail(path, 1, fmt::format("column \"{}\" is named twice", name));
    if (name == "id") id_column = c;
    m.columns.push_back(name);
  }
  if (id_column == header.size()) fail(path, 1, "the header has no \"id\" column (id,plan,… : one row per plan)");
  std::set<std::string> ids;
  while (pos < text.size()) {
    const int row_line = line;
    const std::vector<std::string> fields = read_record(text, pos, line, path);
    if (blank(fields)) continue;
    if (fields.size() != header.size())
      fail(path, row_line, fmt::format("{} fields, the header has {}", fields.size(), header.size()));
    BatchRow row;
    row.index = m.rows.size(), row.line = row_line;
    row.id = trim(fields[id_column]);
    check_id(row.id, path, row_line);
    if (!ids.insert(row.id).second) fail(path, row_line, fmt::format("id \"{}\" is used by an earlier row", row.id));
    for (std::size_t c = 0; c < fields.size(); ++c)
      if (c != id_column && !trim(fields[c]).empty()) row.cells.emplace_back(m.columns[c], trim(fields[c]));
    m.rows.push_back(std::move(row));
  }
  if (m.rows.empty()) throw Error(ErrorCategory::kInput, path + ": the manifest has a header but no rows");
  return m;
}

namespace {

std::optional<long> env_number(const char* name) {
  const char* v = std::getenv(name);
  if (!v || !*v) return std::nullopt;
  char* end = nullptr;
  const long n = std::strtol(v, &end, 10);
  if (*end != '\0' || n < 0) throw_usage_error(fmt::format("{}={} is not a non-negative whole number", name, v));
  return n;
}

Shard checked(long k, long n, const std::string& source) {
  if (n < 1 || k < 0 || k >= n) throw_usage_error(fmt::format("{} is not a shard K/N with 0 <= K < N", source));
  return Shard{static_cast<int>(k), static_cast<int>(n), source};
}

}  // namespace

Shard resolve_shard(const std::string& option, std::optional<int> shard_count) {
  if (!option.empty()) {
    std::string_view s = option;
    const auto k = leading_number(s);
    const bool slash = !s.empty() && s[0] == '/';
    if (slash) s.remove_prefix(1);
    const auto n = slash ? leading_number(s) : std::nullopt;
    if (!k || !n || !s.empty()) throw_usage_error("--shard " + option + ": give K/N, e.g. 0/4 (shards 0 to N-1)");
    return checked(*k, *n, "--shard " + option);
  }
  if (const auto id = env_number("SLURM_ARRAY_TASK_ID")) {
    if (const auto count = env_number("SLURM_ARRAY_TASK_COUNT"); count && !env_number("SLURM_ARRAY_TASK_MIN"))
      return checked(*id, *count, fmt::format("SLURM_ARRAY_TASK_ID={} of SLURM_ARRAY_TASK_COUNT={}", *id, *count));
    const auto lo = env_number("SLURM_ARRAY_TASK_MIN"), hi = env_number("SLURM_ARRAY_TASK_MAX");
    if (!lo || !hi) throw_usage_error("SLURM_ARRAY_TASK_ID is set without SLURM_ARRAY_TASK_COUNT or SLURM_ARRAY_TASK_MIN/MAX");
    const long step = env_number("SLURM_ARRAY_TASK_STEP").value_or(1);
    if (step < 1 || *id < *lo || *id > *hi || (*id - *lo) % step != 0)
      throw_usage_error(fmt::format("SLURM_ARRAY_TASK_ID={} is not in the array {}-{}:{}", *id, *lo, *hi, step));
    // An array given as a list (--array=1,4,9) is not a range: its tasks are not the shards 0..N-1.
    if (const auto count = env_number("SLURM_ARRAY_TASK_COUNT"); count && *count != (*hi - *lo) / step + 1)
      throw_usage_error(
          fmt::format("the Slurm array {}-{}:{} has {} tasks, not a range of shards: use --array=0-N or --shard K/N", *lo, *hi,
                      step, *count));
    return checked((*id - *lo) / step, (*hi - *lo) / step + 1,
                   fmt::format("SLURM_ARRAY_TASK_ID={} of the array {}-{}:{}", *id, *lo, *hi, step));
  }
  if (const auto index = env_number("AWS_BATCH_JOB_ARRAY_INDEX")) {
    if (!shard_count) throw_usage_error("AWS_BATCH_JOB_ARRAY_INDEX is set: give the array size as --shard-count N");
    return checked(*index, *shard_count, fmt::format("AWS_BATCH_JOB_ARRAY_INDEX={} of --shard-count {}", *index, *shard_count));
  }
  if (shard_count) throw_usage_error("--shard-count without AWS_BATCH_JOB_ARRAY_INDEX (use --shard K/N)");
  return Shard{};
}

}  // namespace vantage::cli
