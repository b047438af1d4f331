#include "vantage/report/fill_gaps_json.hpp"

#include "record_json.hpp"

namespace vantage::report {

using nlohmann::json;
using nlohmann::ordered_json;

void write_fill_gaps_json(const std::string& path, const FillGapsRecord& r) {
  ordered_json j;
  j["count_before"] = r.count_before;
  j["added"] = r.added;
  j["count"] = r.count;
  j["coverage_before"] = r.coverage_before;
  j["coverage"] = r.coverage;
  j["target_coverage"] = r.target_coverage;
  j["status"] = r.status;
  j["reachable_coverage"] = r.reachable_coverage;
  j["route_length_before_m"] = r.route_length_before_m;
  j["route_length_m"] = r.route_length_m;
  j["closed"] = r.closed;
  j["candidates"] = r.candidates;
  j["inserted_at"] = r.inserted_at;
  j["camera"] = detail::camera_json(r.camera);
  j["inputs"] = r.inputs;
  j["seconds"] = r.seconds;
  detail::write_json_file(path, j);
}

FillGapsRecord read_fill_gaps_json(const std::string& path) {
  const json j = detail::read_json_file(path);
  using detail::field;
  FillGapsRecord r;
  r.count_before = field(j, "count_before", r.count_before, path);
  r.added = field(j, "added", r.added, path);
  r.count = field(j, "count", r.count, path);
  r.coverage_before = field(j, "coverage_before", r.coverage_before, path);
  r.coverage = field(j, "coverage", r.coverage, path);
  r.target_coverage = field(j, "target_coverage", r.target_coverage, path);
  r.status = field(j, "status", r.status, path);
  r.reachable_coverage = field(j, "reachable_coverage", r.reachable_coverage, path);
  r.route_length_before_m = field(j, "route_length_before_m", r.route_length_before_m, path);
  r.route_length_m = field(j, "route_length_m", r.route_length_m, path);
  r.closed = field(j, "closed", r.closed, path);
  r.candidates = field(j, "candidates", r.candidates, path);
  r.inserted_at = field(j, "inserted_at", r.inserted_at, path);
  if (j.contains("camera")) r.camera = detail::camera_from_json(j["camera"], path);
  r.inputs = field(j, "inputs", r.inputs, path);
  r.seconds = field(j, "seconds", r.seconds, path);
  return r;
}

}  // namespace vantage::report
