#include "json_stream.hpp"

#include "vantage/core/error.hpp"

namespace vantage::report::detail {

JsonObjectStream::JsonObjectStream(std::ostream& out) : out_(out) { out_ << '{'; }

void JsonObjectStream::member_key(const std::string& key) {
  if (in_array_) throw Error(ErrorCategory::kInternal, "JsonObjectStream: a member while an array is open");
  out_ << (first_member_ ? "\n  " : ",\n  ") << nlohmann::ordered_json(key).dump() << ": ";
  first_member_ = false;
}

void JsonObjectStream::value_at(const nlohmann::ordered_json& value, int depth) {
  // dump(2) of a nested value is its own dump(2) with every line after the first indented by
  // the depth: JSON strings never hold a raw newline (it is escaped), so each '\n' is a line break.
  text_ = value.dump(2);
  const std::string indent(static_cast<std::size_t>(2 * depth), ' ');
  std::size_t start = 0;
  for (std::size_t nl = text_.find('\n'); nl != std::string::npos; nl = text_.find('\n', start)) {
    out_.write(text_.data() + start, static_cast<std::streamsize>(nl + 1 - start));
    out_ << indent;
    start = nl + 1;
  }
  out_.write(text_.data() + start, static_cast<std::streamsize>(text_.size() - start));
}

void JsonObjectStream::put(const std::string& key, const nlohmann::ordered_json& value) {
  member_key(key);
  value_at(value, 1);
}

void JsonObjectStream::begin_array(const std::string& key) {
  member_key(key);
  in_array_ = true, first_element_ = true;
}

void JsonObjectStream::element(const nlohmann::ordered_json& value) {
  if (!in_array_) throw Error(ErrorCategory::kInternal, "JsonObjectStream: an element outside an array");
  out_ << (first_element_ ? "[\n    " : ",\n    ");
  first_element_ = false;
  value_at(value, 2);
}

void JsonObjectStream::end_array() {
  if (!in_array_) throw Error(ErrorCategory::kInternal, "JsonObjectStream: end_array without begin_array");
  out_ << (first_element_ ? "[]" : "\n  ]");
  in_array_ = false;
}

void JsonObjectStream::finish() {
  if (in_array_) throw Error(ErrorCategory::kInternal, "JsonObjectStream: finish with an array open");
  out_ << (first_member_ ? "}\n" : "\n}\n");
}

}  // namespace vantage::report::detail
