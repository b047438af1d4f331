#pragma once
// The manifest of `vantage batch`: a CSV whose rows are plans to audit on one site, and the
// share of its rows one shard of a job array runs.
#include <cstddef>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace vantage::cli {

/// One row: its place in the manifest, its id and its non-empty cells by column.
struct BatchRow {
  std::size_t index = 0;  ///< 0-based among the manifest's rows (the shard key)
  int line = 0;           ///< 1-based line of the file, for messages
  std::string id;
  std::vector<std::pair<std::string, std::string>> cells;  ///< (column, value), header order, empty cells left out
};

struct BatchManifest {
  std::string path;
  std::string sha256;                ///< of the file, so that merged shards are known to share it
  std::vector<std::string> columns;  ///< as written in the header, `id` included
  std::vector<BatchRow> rows;
};

/// Reads a manifest: a header row naming `id` and further columns (RFC 4180 quoting, a UTF-8 BOM
/// and CRLF line ends accepted, blank lines skipped). Throws vantage::Error (kInput) naming the file
/// and line: no `id` column, a column named twice or empty, a row with more or fewer fields than the
/// header, an empty, duplicate or unsafe id (it names a folder: letters, digits, `.`, `_`, `-`, not
/// starting with `.`; not a summary file's name), an unterminated quote, no rows.
BatchManifest read_batch_manifest(const std::string& path);

/// The rows shard K of N runs: index mod N = K.
struct Shard {
  int k = 0, n = 1;
  std::string source;  ///< "--shard", "SLURM_ARRAY_TASK_ID …", "" when unsharded
  bool sharded() const { return n > 1 || !source.empty(); }
  bool runs(std::size_t index) const { return static_cast<int>(index % static_cast<std::size_t>(n)) == k; }
};

/// The shard from `--shard K/N` (`option`, may be empty), else from the scheduler's environment:
/// SLURM_ARRAY_TASK_ID with SLURM_ARRAY_TASK_COUNT, or SLURM_ARRAY_TASK_MIN/MAX (and _STEP);
/// AWS_BATCH_JOB_ARRAY_INDEX with `shard_count` (AWS does not export the array size). Throws a
/// usage error naming the option or variable for a value that is not a shard (K >= N, not a number).
Shard resolve_shard(const std::string& option, std::optional<int> shard_count);

}  // namespace vantage::cli
