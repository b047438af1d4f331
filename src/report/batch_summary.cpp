// summary.csv / summary.json of `vantage batch`, and the merge of a job array's shard summaries.
#include "vantage/report/batch_summary.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <ostream>
#include <string_view>
#include <utility>

#include "vantage/core/error.hpp"
#include "vantage/io/atomic_file.hpp"

namespace vantage::report {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

// RFC 4180: quoted when it holds a comma, a quote or a line end.
std::string csv_field(const std::string& s) {
  if (s.find_first_of(",\"\r\n") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

std::string number(double v, int digits) { return std::isfinite(v) ? fmt::format("{:.{}f}", v, digits) : ""; }

json number_json(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

json count_json(const std::optional<std::size_t>& n) { return n ? json(*n) : json(nullptr); }
std::string count_text(const std::optional<std::size_t>& n) { return n ? std::to_string(*n) : std::string(); }
std::optional<std::size_t> count_of(const json& j) {
  return j.is_null() ? std::nullopt : std::optional<std::size_t>(j.get<std::size_t>());
}

json result_json(const BatchResult& r) {
  json j = {{"row", r.row}, {"id", r.id}, {"command", r.command}, {"status", r.ok ? "ok" : "error"}};
  if (r.ok) {
    j["coverage"] = number_json(r.coverage), j["covered_area_m2"] = number_json(r.covered_area_m2);
    j["holes"] = count_json(r.holes), j["unsafe_legs"] = count_json(r.unsafe_legs);
    j["gsd_p95_cm"] = number_json(r.gsd_p95_cm);
  } else {
    for (const char* k : {"coverage", "covered_area_m2", "holes", "unsafe_legs", "gsd_p95_cm"}) j[k] = nullptr;
  }
  j["seconds"] = r.seconds, j["message"] = r.message;
  return j;
}

BatchResult result_of(const json& j) {
  BatchResult r;
  r.row = j.at("row").get<std::size_t>(), r.id = j.at("id").get<std::string>();
  r.command = j.value("command", std::string("audit"));
  r.ok = j.at("status").get<std::string>() == "ok";
  const auto num = [&](const char* k) { return j.at(k).is_null() ? NAN : j.at(k).get<double>(); };
  if (r.ok) {
    r.coverage = num("coverage"), r.covered_area_m2 = num("covered_area_m2"), r.gsd_p95_cm = num("gsd_p95_cm");
    r.holes = count_of(j.at("holes")), r.unsafe_legs = count_of(j.at("unsafe_legs"));
  }
  r.seconds = j.at("seconds").get<double>(), r.message = j.at("message").get<std::string>();
  return r;
}

void write_csv(const std::string& path, const std::vector<BatchResult>& results) {
  io::write_file_atomically(path, [&](std::ostream& o) {
    o << "id,status,coverage,covered_area_m2,holes,unsafe_legs,gsd_p95_cm,seconds,message\n";
    for (const auto& r : results)
      o << csv_field(r.id) << ',' << (r.ok ? "ok" : "error") << ',' << (r.ok ? number(r.coverage, 6) : "") << ','
        << (r.ok ? number(r.covered_area_m2, 2) : "") << ',' << (r.ok ? count_text(r.holes) : "") << ','
        << (r.ok ? count_text(r.unsafe_legs) : "") << ',' << (r.ok ? number(r.gsd_p95_cm, 3) : "") << ',' << number(r.seconds, 3)
        << ',' << csv_field(r.message) << '\n';
  });
}

void write_json(const std::string& path, const json& j) {
  io::write_file_atomically(path, [&](std::ostream& o) { o << j.dump(2) << '\n'; });
}

json summary_json(const std::string& manifest, const std::string& sha, std::size_t rows, const json& shard,
                  const std::vector<BatchResult>& results) {
  std::size_t failed = 0;
  json list = json::array();
  for (const auto& r : results) failed += r.ok ? 0 : 1, list.push_back(result_json(r));
  return {{"manifest", manifest},       {"manifest_sha256", sha},
          {"manifest_rows", rows},      {"shard", shard},
          {"rows_run", results.size()}, {"succeeded", results.size() - failed},
          {"failed", failed},           {"results", list}};
}

[[noreturn]] void merge_error(const std::string& what) { throw Error(ErrorCategory::kInput, what); }

json read_json(const std::string& path) {
  std::ifstream in(path);
  try {
    return json::parse(in);
  } catch (const json::exception&) {
    merge_error(path + ": not a summary written by vantage batch (unreadable JSON)");
  }
}

// Digits at the start of `s` (at most 9), advanced past; -1 when there are none.
int take_number(std::string_view& s) {
  std::size_t d = 0;
  while (d < s.size() && d < 10 && std::isdigit(static_cast<unsigned char>(s[d]))) ++d;
  if (d == 0 || d > 9) return -1;
  const int v = std::stoi(std::string(s.substr(0, d)));
  s.remove_prefix(d);
  return v;
}

bool take(std::string_view& s, std::string_view prefix) {
  if (s.substr(0, prefix.size()) != prefix) return false;
  s.remove_prefix(prefix.size());
  return true;
}

// "summary-K-of-N.csv|json" → ((K, N), ".csv"|".json"); "summary.csv|json" → ((-1, -1), …).
std::optional<std::pair<std::pair<int, int>, std::string>> shard_of_summary_file(const std::string& name) {
  std::string_view s = name;
  if (!take(s, "summary")) return std::nullopt;
  std::pair<int, int> kn{-1, -1};
  if (take(s, "-")) {
    kn.first = take_number(s);
    if (kn.first < 0 || !take(s, "-of-") || (kn.second = take_number(s)) < 0) return std::nullopt;
  }
  if (s != ".csv" && s != ".json") return std::nullopt;
  return std::pair{kn, std::string(s)};
}

}  // namespace

bool is_summary_file_name(const std::string& name) { return shard_of_summary_file(name).has_value(); }

std::string summary_stem(const BatchSummaryInfo& info) {
  return info.sharded ? fmt::format("summary-{}-of-{}", info.shard, info.shards) : std::string("summary");
}

void write_batch_summary(const std::string& dir, const BatchSummaryInfo& info, const std::vector<BatchResult>& results) {
  const std::string stem = (fs::path(dir) / summary_stem(info)).string();
  const json shard_json =
      info.sharded ? json{{"k", info.shard}, {"n", info.shards}, {"source", info.shard_source}} : json(nullptr);
  write_json(stem + ".json", summary_json(info.manifest, info.manifest_sha256, info.manifest_rows, shard_json, results));
  write_csv(stem + ".csv", results);
}

MergedSummary merge_batch_summaries(const std::string& dir) {
  std::map<int, std::string> files;
  int n = 0;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    const auto shard = shard_of_summary_file(e.path().filename().string());
    if (!shard || shard->second != ".json") continue;
    const int k = shard->first.first, nk = shard->first.second;
    if (n != 0 && nk != n) merge_error(fmt::format("{}: shards of {} and of {} runs in one folder", dir, n, nk));
    n = nk, files[k] = e.path().string();
  }
  if (ec) merge_error(dir + ": cannot read the folder (" + ec.message() + ")");
  if (files.empty()) merge_error(dir + ": no shard summaries (summary-K-of-N.json) to merge");
  std::string missing;
  for (int k = 0; k < n; ++k)
    if (!files.count(k)) missing += (missing.empty() ? "" : ", ") + std::to_string(k);
  if (!missing.empty()) merge_error(fmt::format("{}: shard(s) {} of {} have no summary yet", dir, missing, n));
  std::string manifest, sha;
  std::size_t rows = 0;
  std::vector<BatchResult> all;
  for (const auto& [k, path] : files) {
    const json j = read_json(path);
    try {
      if (sha.empty()) manifest = j.at("manifest"), sha = j.at("manifest_sha256"), rows = j.at("manifest_rows");
      else if (j.at("manifest_sha256") != sha) merge_error(path + ": a summary of another manifest (checksums differ)");
      for (const auto& r : j.at("results")) all.push_back(result_of(r));
    } catch (const json::exception& e) {
      merge_error(path + ": not a summary written by vantage batch (" + std::string(e.what()).substr(0, 120) + ")");
    }
    (void)k;
  }
  std::sort(all.begin(), all.end(), [](const BatchResult& a, const BatchResult& b) { return a.row < b.row; });
  for (std::size_t i = 0; i < all.size(); ++i) {
    if (all[i].row >= rows) merge_error(fmt::format("{}: row {} is not in the manifest's {} rows", dir, all[i].row, rows));
    if (i > 0 && all[i].row == all[i - 1].row)
      merge_error(fmt::format("{}: row {} ({}) is in two shards", dir, all[i].row, all[i].id));
  }
  if (all.size() != rows)
    merge_error(fmt::format("{}: {} of the manifest's {} rows are in the shard summaries", dir, all.size(), rows));
  write_json((fs::path(dir) / "summary.json").string(), summary_json(manifest, sha, rows, json{{"merged_shards", n}}, all));
  write_csv((fs::path(dir) / "summary.csv").string(), all);
  MergedSummary out;
  out.rows = rows, out.shards = static_cast<std::size_t>(n);
  for (const auto& r : all) out.failed += r.ok ? 0 : 1;
  return out;
}

}  // namespace vantage::report
