#pragma once
// Private: a result file's top-level JSON object written member by member, byte for byte as
// nlohmann's dump(2) writes the whole document, so that its long arrays (a million waypoints,
// camera positions, legs) go to the file one record at a time and never live as one DOM (a DOM
// object per waypoint is several KB; issue 33's ≤ 1 KB per waypoint).
#include <nlohmann/json.hpp>

#include <ostream>
#include <string>

namespace vantage::report::detail {

class JsonObjectStream {
 public:
  /// Starts the object on `out` (which must outlive this writer).
  explicit JsonObjectStream(std::ostream& out);
  /// One member "key": value. Keys are written in call order; a key given twice is written
  /// twice (the caller's job to avoid, as for an ordered_json built key by key).
  void put(const std::string& key, const nlohmann::ordered_json& value);
  /// Starts the array member "key"; element() appends to it, end_array() closes it ("[]" when
  /// no element was added). No put() or begin_array() while an array is open.
  void begin_array(const std::string& key);
  void element(const nlohmann::ordered_json& value);
  void end_array();
  /// Closes the object and writes the final newline (as write_json_file does). Call once.
  void finish();

 private:
  void member_key(const std::string& key);
  // `value` as dump(2) writes it at nesting depth `depth` (two spaces per level).
  void value_at(const nlohmann::ordered_json& value, int depth);

  std::ostream& out_;
  bool first_member_ = true;
  bool in_array_ = false, first_element_ = true;
  std::string text_;  // scratch: one value's dump, reused
};

}  // namespace vantage::report::detail
