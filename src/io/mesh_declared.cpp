#include "mesh_declared.hpp"

#include <fmt/format.h>

#include <nlohmann/json.hpp>

#include <array>
#include <cctype>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <sstream>
#include <string_view>
#include <vector>

#include "input_text.hpp"
#include "vantage/core/budget.hpp"
#include "vantage/core/error.hpp"
#include "vantage/core/isolated.hpp"

namespace vantage::io::detail {
namespace fs = std::filesystem;

namespace {

std::string lower_extension(const std::string& path) {
  std::string ext = fs::path(path).extension().string();
  if (!ext.empty()) ext.erase(0, 1);
  return to_lower(ext);
}

// ---- PLY ------------------------------------------------------------------------------------

Declared check_ply(const std::string& path, const Budget& budget) {
  std::ifstream in(path, std::ios::binary);
  std::string line;
  long lineno = 0;
  bool ascii = false;
  struct Element {
    std::string name;
    double count = 0.0;
    double min_bytes = 0.0;
  };
  std::vector<Element> elements;
  bool ended = false;
  // A header is a few dozen lines; 10 000 bounds the scan of a file that only claims to be PLY.
  while (lineno < 10000 && std::getline(in, line)) {
    ++lineno;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    std::istringstream ls(line);
    std::string word;
    ls >> word;
    if (word == "format") {
      std::string f;
      ls >> f;
      ascii = f == "ascii";
    } else if (word == "element") {
      Element e;
      ls >> e.name >> e.count;
      if (!ls || !(e.count >= 0.0)) throw_input_error(path, lineno, "PLY element needs a name and a count");
      elements.push_back(e);
    } else if (word == "property" && !elements.empty()) {
      std::string type;
      ls >> type;
      if (type == "list") ls >> type;  // a list holds at least its count
      const double size = (type == "char" || type == "uchar" || type == "int8" || type == "uint8")       ? 1.0
                          : (type == "short" || type == "ushort" || type == "int16" || type == "uint16") ? 2.0
                          : (type == "double" || type == "float64")                                      ? 8.0
                                                                                                         : 4.0;
      // ASCII: at least a digit and a separator per value; binary: the type's size.
      elements.back().min_bytes += ascii ? 2.0 : size;
    } else if (word == "end_header") {
      ended = true;
      break;
    }
  }
  Declared d;
  if (!ended || !in) return d;  // not a header assimp accepts either; let it say why
  d.format = "PLY";
  const double data_bytes = static_cast<double>(fs::file_size(path)) - static_cast<double>(in.tellg());
  double vertices = 0.0, faces = 0.0, all = 0.0;
  for (const auto& e : elements) {
    // The last value of an ASCII file may lack its separator.
    if (e.count * e.min_bytes > data_bytes + 1.0)
      throw_input_error(path, 0,
                        fmt::format("PLY declares {:.0f} '{}' elements, more than its {:.0f} bytes of data can hold", e.count,
                                    printable_excerpt(e.name, 20), data_bytes));
    if (e.name == "vertex") vertices = e.count;
    if (e.name == "face") faces = e.count, d.faces = static_cast<std::uint64_t>(e.count);
    all += e.count;
  }
  // Per vertex: assimp's floats and normals, our doubles, the join's hash; per face: both index copies.
  budget.check_memory(vertices * 96.0 + faces * 64.0,
                      fmt::format("{}: its declared {:.0f} vertices and {:.0f} faces", path, vertices, faces));
  if (!ascii) return d;
  // ASCII PLY holds one element per line; assimp makes up the faces of a body that ends early.
  long body_line = lineno + 1, lines_with_data = 0;
  bool line_has_data = false;
  std::array<char, 1 << 16> buf{};
  while (in.read(buf.data(), buf.size()) || in.gcount() > 0) {
    const std::streamsize n = in.gcount();
    for (std::streamsize i = 0; i < n; ++i) {
      const char c = buf[static_cast<std::size_t>(i)];
      if (c == '\n') {
        ++body_line;
        lines_with_data += line_has_data;
        line_has_data = false;
      } else if (std::isalpha(static_cast<unsigned char>(c)) && c != 'e' && c != 'E') {
        throw_input_error(path, body_line, "PLY value is not a number (NaN or Inf?)");
      } else if (!std::isspace(static_cast<unsigned char>(c))) {
        line_has_data = true;
      }
    }
  }
  lines_with_data += line_has_data;
  if (static_cast<double>(lines_with_data) < all)
    throw_input_error(
        path, 0,
        fmt::format("PLY declares {:.0f} elements (one per line in ASCII) but its body has {} lines", all, lines_with_data));
  return d;
}

// ---- OFF ------------------------------------------------------------------------------------

// The OFF reader of assimp 5.2.5 clamps an index past the vertices to the last vertex, drops
// faces of 0 or more than 9 corners, and leaves the vertices of missing lines at 0: each is
// refused here with its line.
Declared check_off(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::string line;
  long lineno = 0;
  // Data lines without comments ('#' to the end) and blank lines, with their line numbers.
  const auto next = [&](std::vector<std::string_view>& fields, std::string& text) {
    while (std::getline(in, text)) {
      ++lineno;
      const std::size_t hash = text.find('#');
      if (hash != std::string::npos) text.erase(hash);
      fields = split_blanks(text);
      if (!fields.empty()) return true;
    }
    return false;
  };
  std::vector<std::string_view> f;
  if (!next(f, line)) return {};
  std::size_t at = 0;
  unsigned dims = 3;
  bool homogeneous = false;  // 4OFF: a w after the coordinates (assimp divides by it)
  std::string head(f[0]);
  const bool header = head.size() >= 3 && head.compare(head.size() - 3, 3, "OFF") == 0;
  if (header) {
    const std::string prefix = head.substr(0, head.size() - 3);
    homogeneous = prefix.find('4') != std::string::npos;
    ++at;
    const bool has_dim = prefix.find('n') != std::string::npos;
    const auto next_line = [&] {
      if (!next(f, line)) throw_input_error(path, lineno, "OFF header has no counts");
      at = 0;
    };
    if (at >= f.size()) next_line();
    if (has_dim) {
      double v = 0;
      if (!parse_number(f[at], v) || v < 1 || v > 3) throw_input_error(path, lineno, "OFF dimension must be 1 to 3");
      dims = static_cast<unsigned>(v);
      if (++at >= f.size()) next_line();
    }
  }
  double counts[2] = {0, 0};
  for (double& c : counts) {
    if (at >= f.size() || !parse_number(f[at], c) || !(c >= 0) || c != std::floor(c) || c > 4294967295.0)
      throw_input_error(path, lineno, "OFF counts must be whole numbers: vertices faces edges");
    ++at;
  }
  Declared d;
  d.format = "OFF";
  d.vertices = static_cast<std::uint64_t>(counts[0]);
  d.faces = static_cast<std::uint64_t>(counts[1]);
  const double data_bytes = static_cast<double>(fs::file_size(path));
  // At least a digit and a separator per coordinate and per face corner (a face has its count
  // and one corner at the least).
  if (counts[0] * 2.0 * dims + counts[1] * 4.0 > data_bytes)
    throw_input_error(path, lineno,
                      fmt::format("OFF declares {:.0f} vertices and {:.0f} faces, more than its {:.0f} bytes can hold", counts[0],
                                  counts[1], data_bytes));
  for (std::uint64_t v = 0; v < *d.vertices; ++v) {
    if (!next(f, line)) throw_input_error(path, lineno, fmt::format("OFF declares {} vertices, the file has {}", *d.vertices, v));
    const unsigned fields = dims + (homogeneous ? 1 : 0);
    if (f.size() < fields) throw_input_error(path, lineno, fmt::format("vertex {} has fewer than {} coordinates", v + 1, fields));
    for (unsigned k = 0; k < fields; ++k) {
      double x = 0;
      if (!parse_number(f[k], x))
        throw_input_error(path, lineno,
                          fmt::format("vertex {}: '{}' is not a number", v + 1, printable_excerpt(std::string(f[k]), 20)));
      if (!std::isfinite(x)) throw_input_error(path, lineno, fmt::format("vertex {} is NaN or infinite", v + 1));
    }
  }
  for (std::uint64_t i = 0; i < *d.faces; ++i) {
    if (!next(f, line)) throw_input_error(path, lineno, fmt::format("OFF declares {} faces, the file has {}", *d.faces, i));
    double n = 0;
    if (!parse_number(f[0], n) || n != std::floor(n) || n < 0)
      throw_input_error(
          path, lineno,
          fmt::format("face {}: corner count '{}' is not a whole number", i + 1, printable_excerpt(std::string(f[0]), 20)));
    if (n == 0 || n > 9)
      throw_input_error(
          path, lineno,
          fmt::format("face {} has {:.0f} corners; assimp reads OFF faces of 1 to 9 corners (triangulate it first)", i + 1, n));
    if (f.size() < n + 1) throw_input_error(path, lineno, fmt::format("face {} lists fewer than its {:.0f} corners", i + 1, n));
    for (std::size_t k = 1; k <= static_cast<std::size_t>(n); ++k) {
      double idx = 0;
      if (!parse_number(f[k], idx) || idx != std::floor(idx) || idx < 0 || idx >= counts[0])
        throw_input_error(path, lineno,
                          fmt::format("face {} refers to vertex '{}' (0-based) of {}", i + 1,
                                      printable_excerpt(std::string(f[k]), 20), *d.vertices));
    }
  }
  return d;
}

// ---- STL ------------------------------------------------------------------------------------

Declared check_stl(const std::string& path) {
  const double size = static_cast<double>(fs::file_size(path));
  std::ifstream in(path, std::ios::binary);
  std::string head(84, '\0');
  in.read(head.data(), 84);
  const std::size_t got = static_cast<std::size_t>(in.gcount());
  Declared d;
  d.format = "STL";
  std::uint32_t count = 0;
  if (got == 84) std::memcpy(&count, head.data() + 80, 4);
  // A binary STL is 84 bytes of header and count plus 50 per triangle; an ASCII one starts with
  // "solid" (some binary exporters write that too, so the size decides first).
  const bool binary = got == 84 && 84.0 + 50.0 * count == size;
  if (binary || (got == 84 && head.compare(0, 5, "solid") != 0)) {
    if (84.0 + 50.0 * count > size)
      throw_input_error(path, 0,
                        fmt::format("binary STL declares {} triangles ({:.0f} bytes) but the file has {:.0f} bytes", count,
                                    84.0 + 50.0 * count, size));
    d.faces = count;
    return d;
  }
  // ASCII: one "facet" keyword per triangle.
  in.clear();
  in.seekg(0);
  std::uint64_t facets = 0;
  for (std::string word; in >> word;) facets += to_lower(word) == "facet";
  d.faces = facets;
  return d;
}

// ---- glTF -----------------------------------------------------------------------------------

std::string base64_decode(std::string_view text) {
  static const std::array<int, 256> table = [] {
    std::array<int, 256> t{};
    t.fill(-1);
    const char* s = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    for (int i = 0; i < 64; ++i) t[static_cast<unsigned char>(s[i])] = i;
    return t;
  }();
  std::string out;
  out.reserve(text.size() * 3 / 4);
  unsigned acc = 0;
  int bits = 0;
  for (const char c : text) {
    const int v = table[static_cast<unsigned char>(c)];
    if (v < 0) continue;  // padding and line breaks
    acc = (acc << 6) | static_cast<unsigned>(v);
    bits += 6;
    if (bits >= 8) {
      bits -= 8;
      out += static_cast<char>((acc >> bits) & 0xff);
    }
  }
  return out;
}

// Meshes of a glTF: JSON and buffers, and the accessors of its triangle primitives checked.
class GltfCheck {
 public:
  GltfCheck(const std::string& path, bool binary) : path_(path) {
    const std::string bytes = read_file_bytes(path);
    std::string json_text;
    if (binary) {
      // GLB: 12-byte header, then chunks (length, type, data): JSON first, BIN optional.
      std::size_t at = 12;
      while (at + 8 <= bytes.size()) {
        std::uint32_t len = 0, type = 0;
        std::memcpy(&len, bytes.data() + at, 4);
        std::memcpy(&type, bytes.data() + at + 4, 4);
        if (at + 8 + len > bytes.size()) break;  // assimp says what is wrong with the chunks
        if (type == 0x4E4F534Au) json_text = bytes.substr(at + 8, len);
        if (type == 0x004E4942u && bin_.empty()) bin_ = bytes.substr(at + 8, len);
        at += 8 + ((len + 3u) & ~3u);
      }
    } else {
      json_text = bytes;
    }
    doc_ = nlohmann::json::parse(json_text, nullptr, false);
  }

  Declared run() {
    Declared d;
    // assimp says why it cannot read it; glTF 1.0 (its own importer) is left to it.
    if (!doc_.is_object() || !doc_.contains("asset") || !doc_["asset"].is_object() ||
        doc_["asset"].value("version", "").rfind("2", 0) != 0)
      return d;
    d.format = "glTF";
    check_compression();
    std::uint64_t triangles = 0;
    const auto& meshes = member("meshes");
    for (std::size_t m = 0; m < meshes.size(); ++m) {
      const auto& prims = meshes[m].contains("primitives") ? meshes[m]["primitives"] : nlohmann::json::array();
      for (std::size_t p = 0; p < prims.size(); ++p) triangles += primitive(prims[p], fmt::format("mesh {} primitive {}", m, p));
    }
    d.triangles = triangles;
    return d;
  }

 private:
  const nlohmann::json& member(const char* key) const {
    static const nlohmann::json empty = nlohmann::json::array();
    return doc_.contains(key) && doc_[key].is_array() ? doc_[key] : empty;
  }

  static bool lists(const nlohmann::json& list, const std::string& name) {
    if (!list.is_array()) return false;
    for (const auto& e : list)
      if (e.is_string() && e.get<std::string>() == name) return true;
    return false;
  }

  void check_compression() const {
    const nlohmann::json required = doc_.contains("extensionsRequired") ? doc_["extensionsRequired"] : nlohmann::json();
    for (const char* ext : {"EXT_meshopt_compression", "KHR_meshopt_compression"})
      if (lists(required, ext))
        throw_input_error(path_, 0,
                          std::string("is compressed with ") + ext +
                              ", which assimp 5.2 cannot decode; decompress it first (e.g. gltf-transform copy in.glb out.glb)");
    if (lists(required, "KHR_draco_mesh_compression"))
      throw_input_error(path_, 0,
                        "is compressed with KHR_draco_mesh_compression, which this assimp cannot decode; decompress it first "
                        "(e.g. gltf-transform copy in.glb out.glb)");
  }

  // The bytes of buffer `b` (data: URI, GLB chunk or a file beside the glTF); null when absent.
  const std::string* buffer(std::size_t b) {
    auto [it, fresh] = buffers_.try_emplace(b);
    if (fresh) it->second = load_buffer(b);
    return it->second ? &*it->second : nullptr;
  }

  std::optional<std::string> load_buffer(std::size_t b) const {
    const auto& list = member("buffers");
    if (b >= list.size() || !list[b].is_object()) return std::nullopt;
    const auto& buf = list[b];
    if (!buf.contains("uri")) return b == 0 && !bin_.empty() ? std::optional<std::string>(bin_) : std::nullopt;
    if (!buf["uri"].is_string()) return std::nullopt;
    const std::string uri = buf["uri"].get<std::string>();
    if (uri.rfind("data:", 0) == 0) {
      const std::size_t comma = uri.find(',');
      if (comma == std::string::npos || uri.find(";base64") > comma) return std::nullopt;
      return base64_decode(std::string_view(uri).substr(comma + 1));
    }
    if (uri.find('%') != std::string::npos || uri.find("://") != std::string::npos) return std::nullopt;
    const fs::path file = fs::path(path_).parent_path() / uri;
    std::error_code ec;
    if (!fs::is_regular_file(file, ec)) return std::nullopt;
    return read_file_bytes(file.string());
  }

  struct View {
    const char* data = nullptr;
    std::size_t count = 0, stride = 0, size = 0;  // element size in bytes
    int component = 0;
  };

  // Accessor `a` as bytes, when it is plain (no sparse substitution, its buffer at hand): its
  // elements are then checked one by one. nullopt when it cannot be read here (assimp may).
  std::optional<View> view(std::size_t a, const std::string& what) {
    const auto& accessors = member("accessors");
    if (a >= accessors.size() || !accessors[a].is_object()) throw_input_error(path_, 0, what + " refers to a missing accessor");
    const auto& acc = accessors[a];
    if (acc.contains("sparse") || !acc.contains("bufferView") || !acc["bufferView"].is_number_unsigned()) return std::nullopt;
    const auto& views = member("bufferViews");
    const std::size_t v = acc["bufferView"].get<std::size_t>();
    if (v >= views.size() || !views[v].is_object() || !views[v].contains("buffer") || !views[v]["buffer"].is_number_unsigned())
      throw_input_error(path_, 0, what + " refers to a missing buffer view");
    const auto& bv = views[v];
    const std::string* bytes = buffer(bv["buffer"].get<std::size_t>());
    if (bytes == nullptr) return std::nullopt;
    View out;
    out.component = acc.value("componentType", 0);
    const int comp_bytes = out.component == 5126 || out.component == 5125   ? 4
                           : out.component == 5123 || out.component == 5122 ? 2
                                                                            : 1;
    const std::string type = acc.value("type", "");
    const int n = type == "VEC3" ? 3 : type == "VEC2" ? 2 : type == "VEC4" ? 4 : 1;
    out.size = static_cast<std::size_t>(comp_bytes * n);
    out.count = acc.value("count", std::size_t(0));
    out.stride = bv.value("byteStride", std::size_t(0));
    if (out.stride == 0) out.stride = out.size;
    // In double: counts and offsets from the file can overflow size_t arithmetic.
    const double start = bv.value("byteOffset", 0.0) + acc.value("byteOffset", 0.0);
    const double end = start + (out.count == 0 ? 0.0 : double(out.count - 1) * double(out.stride) + double(out.size));
    const double view_end = bv.value("byteOffset", 0.0) + bv.value("byteLength", 0.0);
    if (!(start >= 0.0) || end > view_end || view_end > double(bytes->size()))
      throw_input_error(path_, 0, fmt::format("{} (accessor {}) reads past the end of its buffer", what, a));
    out.data = bytes->data() + static_cast<std::size_t>(start);
    return out;
  }

  // Triangles the primitive declares; its positions and indices checked when they can be read.
  std::uint64_t primitive(const nlohmann::json& prim, const std::string& where) {
    if (!prim.is_object() || !prim.contains("attributes") || !prim["attributes"].contains("POSITION")) return 0;
    if (prim.contains("extensions") && prim["extensions"].contains("KHR_draco_mesh_compression")) return 0;
    const int mode = prim.value("mode", 4);
    const std::size_t pos_index = prim["attributes"]["POSITION"].get<std::size_t>();
    const auto pos = view(pos_index, where + " POSITION");
    const std::size_t vertices = member("accessors")[pos_index].value("count", std::size_t(0));
    if (pos && pos->component == 5126 && pos->size == 12)
      for (std::size_t i = 0; i < pos->count; ++i) {
        float xyz[3];
        std::memcpy(xyz, pos->data + i * pos->stride, sizeof xyz);
        if (!std::isfinite(xyz[0]) || !std::isfinite(xyz[1]) || !std::isfinite(xyz[2]))
          throw_input_error(path_, 0,
                            fmt::format("{}: POSITION vertex {} (accessor {}) is NaN or infinite", where, i, pos_index));
      }
    std::size_t corners = vertices;
    if (prim.contains("indices") && prim["indices"].is_number_unsigned()) {
      const std::size_t idx_index = prim["indices"].get<std::size_t>();
      const auto idx = view(idx_index, where + " indices");  // throws for a missing accessor
      corners = member("accessors")[idx_index].value("count", std::size_t(0));
      if (idx)
        for (std::size_t i = 0; i < idx->count; ++i) {
          const char* e = idx->data + i * idx->stride;
          std::uint32_t value = 0;
          if (idx->component == 5125) std::memcpy(&value, e, 4);
          else if (idx->component == 5123)
            value = static_cast<std::uint32_t>(static_cast<unsigned char>(e[0]) | (static_cast<unsigned char>(e[1]) << 8));
          else value = static_cast<unsigned char>(e[0]);
          if (value >= vertices)
            throw_input_error(path_, 0,
                              fmt::format("{}: index {} (accessor {}) is {}, out of range of its {} vertices", where, i,
                                          idx_index, value, vertices));
        }
    }
    if (mode == 4) return corners / 3;
    if (mode == 5 || mode == 6) return corners >= 3 ? corners - 2 : 0;
    return 0;  // points and lines
  }

  std::string path_;
  nlohmann::json doc_;
  std::string bin_;
  std::map<std::size_t, std::optional<std::string>> buffers_;
};

bool starts_with_file(const std::string& path, std::string_view magic) {
  std::ifstream in(path, std::ios::binary);
  std::string head(magic.size(), '\0');
  in.read(head.data(), static_cast<std::streamsize>(head.size()));
  return in.gcount() == static_cast<std::streamsize>(magic.size()) && head == magic;
}

}  // namespace

Declared check_declared(const std::string& path, const Budget& budget) {
  std::string ext = lower_extension(path);
  if (ext.empty()) {  // assimp finds the format by content: so do we, for the formats checked here
    if (starts_with_file(path, "ply")) ext = "ply";
    else if (starts_with_file(path, "glTF")) ext = "glb";
    else if (starts_with_file(path, "OFF")) ext = "off";
  }
  if (ext == "ply") return check_ply(path, budget);
  if (ext == "off") return check_off(path);
  if (ext == "stl") return check_stl(path);
  if (ext == "gltf" || ext == "glb") {
    budget.check_memory(static_cast<double>(fs::file_size(path)) * 2.0, path + ": checking its glTF buffers");
    try {
      return GltfCheck(path, starts_with_file(path, "glTF")).run();
    } catch (const nlohmann::json::exception& e) {
      // A member of the wrong type (a string count, an object for a list).
      throw_input_error(path, 0, "malformed glTF: " + printable_excerpt(e.what()));
    }
  }
  return {};
}

void compare_declared(const Declared& d, const ImportCounts& raw, const std::string& path) {
  const auto differ = [&](const std::optional<std::uint64_t>& declared, std::uint64_t read, const char* what) {
    if (declared && *declared != read)
      throw_input_error(path, 0,
                        fmt::format("{} declares {} {}; assimp read {}: surface would be {}", d.format, *declared, what, read,
                                    read < *declared ? "lost" : "made up"));
  };
  differ(d.vertices, raw.vertices, "vertices");
  differ(d.faces, raw.faces, "faces");
  differ(d.triangles, raw.triangles, "triangles");
}

}  // namespace vantage::io::detail
