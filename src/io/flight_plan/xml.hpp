#pragma once
// Private: pugixml helpers for KML and DJI WPML. Elements are matched by local name, so that
// "altitudeMode" and "gx:altitudeMode", or "wpml:height" under any wpml namespace version
// (1.0.2, 1.0.6, uav.com), are all found.
#include <pugixml.hpp>
#include <string>
#include <string_view>
#include <vector>

#include "io/input_text.hpp"
#include "vantage/core/error.hpp"

namespace vantage::io::detail {

inline std::string_view local_name(const pugi::xml_node& node) {
  std::string_view name = node.name();
  const std::size_t colon = name.find(':');
  return colon == std::string_view::npos ? name : name.substr(colon + 1);
}

/// First child element with this local name (null node when none).
inline pugi::xml_node child_named(const pugi::xml_node& parent, std::string_view name) {
  for (pugi::xml_node c = parent.first_child(); c; c = c.next_sibling()) {
    if (c.type() == pugi::node_element && local_name(c) == name) return c;
  }
  return {};
}

/// All descendant elements with this local name, in document order.
inline void descendants_named(const pugi::xml_node& parent, std::string_view name, std::vector<pugi::xml_node>& out) {
  for (pugi::xml_node c = parent.first_child(); c; c = c.next_sibling()) {
    if (c.type() != pugi::node_element) continue;
    if (local_name(c) == name) out.push_back(c);
    descendants_named(c, name, out);
  }
}

inline std::string text_of(const pugi::xml_node& node) { return std::string(trim(node.text().get())); }

/// Parses `text` into `doc`; throws kInput naming `file` and the line of a syntax error.
inline void load_xml(pugi::xml_document& doc, const std::string& file, const std::string& text) {
  const pugi::xml_parse_result r = doc.load_buffer(text.data(), text.size());
  if (!r) {
    throw_input_error(file, line_of_offset(text, static_cast<std::size_t>(r.offset)),
                      std::string("malformed XML: ") + r.description());
  }
}

/// 1-based line of `node` in `text` (0 when pugixml cannot tell).
inline long line_of(const pugi::xml_node& node, const std::string& text) {
  const std::ptrdiff_t offset = node.offset_debug();
  return offset < 0 ? 0 : line_of_offset(text, static_cast<std::size_t>(offset));
}

/// Adds <name>value</name> under `parent` and returns it.
inline pugi::xml_node add_text(pugi::xml_node parent, const char* name, const std::string& value) {
  pugi::xml_node n = parent.append_child(name);
  n.text().set(value.c_str());
  return n;
}

}  // namespace vantage::io::detail
