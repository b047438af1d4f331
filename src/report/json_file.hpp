#pragma once
// Reading and writing the result files: parse with a one-line error naming the file, read keys
// with a message naming the key when its type is wrong, write atomically.
#include <nlohmann/json.hpp>

#include <optional>
#include <string>

#include "vantage/core/error.hpp"

namespace vantage::report::detail {

/// Parses `path`; kIo when unreadable, kInput "malformed JSON" otherwise.
nlohmann::json read_json_file(const std::string& path);
/// Writes `j` indented, atomically.
void write_json_file(const std::string& path, const nlohmann::ordered_json& j);

/// j[key] as T, `fallback` when absent or null; kInput naming file and key for a wrong type.
template <class T>
T field(const nlohmann::json& j, const char* key, const T& fallback, const std::string& path) {
  if (!j.is_object() || !j.contains(key) || j[key].is_null()) return fallback;
  try {
    return j[key].get<T>();
  } catch (const nlohmann::json::exception&) {
    throw_input_error(path, 0, std::string("key \"") + key + "\" has the wrong type");
  }
}
/// An optional number: nullopt when absent or null.
std::optional<double> optional_number(const nlohmann::json& j, const char* key, const std::string& path);
/// Null for an unset optional.
inline nlohmann::ordered_json or_null(const std::optional<double>& v) { return v ? nlohmann::ordered_json(*v) : nullptr; }

}  // namespace vantage::report::detail
