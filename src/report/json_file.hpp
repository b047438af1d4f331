#pragma once
// Reading and writing the result files: parse with a one-line error naming the file, read keys
// with a message naming the key when its type is wrong, write atomically.
#include <nlohmann/json.hpp>

#include <optional>
#include <string>
#include <type_traits>
#include <variant>
#include <vector>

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

/// One key of a result file and the record member it holds: the schema is one table per record,
/// read by both the writer and the reader, so the two cannot drift apart.
template <class R>
struct Key {
  const char* name;
  std::variant<double R::*, std::size_t R::*, bool R::*, std::string R::*, std::vector<std::string> R::*,
               std::vector<std::size_t> R::*, std::optional<double> R::*>
      member;
};

/// j[name] = r.*member for every key (an unset optional as null).
template <class R>
void put_keys(nlohmann::ordered_json& j, const R& r, const std::vector<Key<R>>& keys) {
  for (const auto& k : keys)
    std::visit(
        [&](auto m) {
          if constexpr (std::is_same_v<decltype(m), std::optional<double> R::*>) j[k.name] = or_null(r.*m);
          else j[k.name] = r.*m;
        },
        k.member);
}

/// r.*member = j[name] for every key present (absent or null keys keep r's value).
template <class R>
void get_keys(const nlohmann::json& j, R& r, const std::vector<Key<R>>& keys, const std::string& path) {
  for (const auto& k : keys)
    std::visit(
        [&](auto m) {
          if constexpr (std::is_same_v<decltype(m), std::optional<double> R::*>) r.*m = optional_number(j, k.name, path);
          else r.*m = field(j, k.name, r.*m, path);
        },
        k.member);
}

}  // namespace vantage::report::detail
