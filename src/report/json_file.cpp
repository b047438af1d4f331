#include "json_file.hpp"

#include <cstdint>
#include <fstream>
#include <vector>

#include "vantage/core/error.hpp"
#include "vantage/io/atomic_file.hpp"

namespace vantage::report::detail {

nlohmann::json read_json_file(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw_io_error(path, "cannot open");
  try {
    return nlohmann::json::parse(in);
  } catch (const nlohmann::json::parse_error&) {
    throw_input_error(path, 0, "malformed JSON");
  }
}

void write_json_file(const std::string& path, const nlohmann::ordered_json& j) {
  io::write_file_atomically(path, [&](std::ostream& os) { os << j.dump(2) << '\n'; });
}

std::optional<double> optional_number(const nlohmann::json& j, const char* key, const std::string& path) {
  if (!j.is_object() || !j.contains(key) || j[key].is_null()) return std::nullopt;
  return field<double>(j, key, 0.0, path);
}

}  // namespace vantage::report::detail
