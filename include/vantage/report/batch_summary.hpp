#pragma once
/// The summary a batch of runs writes (`vantage batch`: summary.csv and summary.json, or one pair
/// per shard of a job array) and the merge of the shards' summaries into one.
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

namespace vantage::report {

/// The manifest the rows came from and the shard of it this run ran.
struct BatchSummaryInfo {
  std::string manifest;         ///< its path, as given
  std::string manifest_sha256;  ///< so that merged shards are known to share it
  std::size_t manifest_rows = 0;
  bool sharded = false;
  int shard = 0, shards = 1;
  std::string shard_source;  ///< "--shard 1/4", "SLURM_ARRAY_TASK_ID=…"
};

/// One manifest row's outcome. The numbers are NaN (empty in the CSV, null in the JSON) for a
/// row that failed.
struct BatchResult {
  std::size_t row = 0;  ///< the row's index in the manifest
  std::string id;
  std::string command = "audit";
  bool ok = false;
  double coverage = 0.0, covered_area_m2 = 0.0, gsd_p95_cm = 0.0;
  std::optional<std::size_t> holes, unsafe_legs;  ///< empty where the command has none (optimize)
  double seconds = 0.0;
  std::string message;  ///< the row's one-line error, empty when it succeeded
};

/// True for the names the summaries take (summary.csv, summary-3-of-8.json …): no row may use one.
bool is_summary_file_name(const std::string& name);

/// The summary's file stem: "summary", or "summary-K-of-N" for shard K of N.
std::string summary_stem(const BatchSummaryInfo& info);

/// Writes DIR/<stem>.csv (id,status,coverage,covered_area_m2,holes,unsafe_legs,gsd_p95_cm,seconds,message)
/// and DIR/<stem>.json (the same rows with the manifest, its checksum and row count, and the shard),
/// each atomically. Throws vantage::Error (kIo) naming the file.
void write_batch_summary(const std::string& dir, const BatchSummaryInfo& info, const std::vector<BatchResult>& results);

/// What a merge found.
struct MergedSummary {
  std::size_t rows = 0, failed = 0, shards = 0;
};

/// `vantage batch --merge DIR`: reads every DIR/summary-K-of-N.json, checks that they come from
/// one manifest (checksum) and one N, that every shard 0..N-1 is there once and that every
/// manifest row is there exactly once, then writes DIR/summary.csv and DIR/summary.json. Throws
/// vantage::Error (kInput) naming the file and what is missing or twice; nothing is written then.
MergedSummary merge_batch_summaries(const std::string& dir);

}  // namespace vantage::report
