// The mesh sidecar `<mesh>.georef.json` (declared in georeference.hpp).
#include <filesystem>
#include <nlohmann/json.hpp>
#include <ostream>

#include "input_text.hpp"
#include "vantage/core/error.hpp"
#include "vantage/io/atomic_file.hpp"
#include "vantage/io/georeference.hpp"

namespace vantage::io {

std::string georeference_sidecar_path(const std::string& mesh_path) { return mesh_path + ".georef.json"; }

std::optional<Georeference> read_georeference_sidecar(const std::string& mesh_path) {
  const std::string path = georeference_sidecar_path(mesh_path);
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) return std::nullopt;
  const std::string text = detail::read_file_bytes(path);
  nlohmann::json doc;
  try {
    doc = nlohmann::json::parse(detail::strip_bom(text));
  } catch (const nlohmann::json::parse_error& e) {
    throw_input_error(path, detail::line_of_offset(text, e.byte), "malformed JSON");
  }
  if (!doc.is_object() || !doc.contains("crs") || !doc["crs"].is_string()) {
    throw_input_error(path, 0, "missing \"crs\" (a string such as \"EPSG:32610\")");
  }
  Vec3 origin = Vec3::Zero();
  if (doc.contains("origin")) {
    const auto& o = doc["origin"];
    if (!o.is_array() || o.size() < 2 || o.size() > 3 ||
        !std::all_of(o.begin(), o.end(), [](const nlohmann::json& v) { return v.is_number(); })) {
      throw_input_error(path, 0, "\"origin\" must be [E, N] or [E, N, U] (numbers, CRS units)");
    }
    for (std::size_t i = 0; i < o.size(); ++i) origin[static_cast<int>(i)] = o[i].get<double>();
  }
  try {
    return Georeference(doc["crs"].get<std::string>(), origin);
  } catch (const Error& e) {
    throw_input_error(path, 0, e.what());
  }
}

void write_georeference_sidecar(const std::string& mesh_path, const Georeference& georef) {
  nlohmann::ordered_json doc;
  doc["crs"] = georef.definition();
  doc["origin"] = {georef.origin().x(), georef.origin().y(), georef.origin().z()};
  write_file_atomically(georeference_sidecar_path(mesh_path), [&](std::ostream& out) { out << doc.dump(2) << '\n'; });
}

}  // namespace vantage::io
