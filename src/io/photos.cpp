// A folder of photos: the files --photos-glob selects, and their metadata read in isolated
// batches (a crash inside exiv2 costs one photo, not the run).
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <system_error>

#include "photo_exif.hpp"
#include "vantage/core/error.hpp"
#include "vantage/core/isolated.hpp"
#include "vantage/io/photos.hpp"

namespace vantage::io {
namespace fs = std::filesystem;
using nlohmann::json;

bool photo_glob_match(const std::string& pattern, const std::string& name) {
  // Iterative wildcard match with one backtrack point (the last '*'): linear in practice.
  std::size_t p = 0, n = 0, star = std::string::npos, mark = 0;
  const auto same = [](char a, char b) {
    return std::tolower(static_cast<unsigned char>(a)) == std::tolower(static_cast<unsigned char>(b));
  };
  while (n < name.size()) {
    if (p < pattern.size() && (pattern[p] == '?' || (pattern[p] != '*' && same(pattern[p], name[n])))) {
      ++p, ++n;
    } else if (p < pattern.size() && pattern[p] == '*') {
      star = p++, mark = n;
    } else if (star != std::string::npos) {
      p = star + 1, n = ++mark;
    } else {
      return false;
    }
  }
  while (p < pattern.size() && pattern[p] == '*') ++p;
  return p == pattern.size();
}

std::vector<std::string> find_photo_files(const std::string& folder, const std::vector<std::string>& globs,
                                          std::size_t* ignored) {
  std::vector<std::string> files;
  std::size_t others = 0;
  std::error_code ec;
  fs::recursive_directory_iterator it(folder, fs::directory_options::skip_permission_denied, ec), end;
  if (ec) throw_io_error(folder, "cannot list the photo folder: " + ec.message());
  for (; it != end; it.increment(ec)) {
    if (ec) throw_io_error(folder, "cannot list the photo folder: " + ec.message());
    std::error_code fe;
    if (!it->is_regular_file(fe)) continue;
    const std::string name = it->path().filename().string();
    const bool match = std::any_of(globs.begin(), globs.end(), [&](const std::string& g) { return photo_glob_match(g, name); });
    if (match) files.push_back(it->path().string());
    else ++others;
  }
  std::sort(files.begin(), files.end());
  if (ignored) *ignored = others;
  return files;
}

namespace {

json opt(const std::optional<double>& v) { return v ? json(*v) : json(); }
std::optional<double> opt_of(const json& j) { return j.is_null() ? std::nullopt : std::optional<double>(j.get<double>()); }

json to_json(const PhotoMetadata& m) {
  return json{{"file", m.file},
              {"source", m.source},
              {"x", m.xy ? json(m.xy->x()) : json()},
              {"y", m.xy ? json(m.xy->y()) : json()},
              {"crs", m.crs},
              {"gps_alt", opt(m.gps_altitude_m)},
              {"rel_alt", opt(m.relative_altitude_m)},
              {"abs_alt", opt(m.absolute_altitude_m)},
              {"yaw", opt(m.yaw_deg)},
              {"pitch", opt(m.pitch_deg)},
              {"roll", opt(m.roll_deg)},
              {"yaw_source", m.yaw_source},
              {"pitch_source", m.pitch_source},
              {"roll_source", m.roll_source},
              {"time", m.time},
              {"focal", opt(m.focal_mm)},
              {"focal35", opt(m.focal_35mm)},
              {"w", m.width_px},
              {"h", m.height_px},
              {"make", m.make},
              {"model", m.model}};
}

PhotoMetadata from_json(const json& j) {
  PhotoMetadata m;
  m.file = j.at("file").get<std::string>();
  m.source = j.at("source").get<std::string>();
  if (!j.at("x").is_null()) m.xy = Vec2(j.at("x").get<double>(), j.at("y").get<double>());
  m.crs = j.at("crs").get<std::string>();
  m.gps_altitude_m = opt_of(j.at("gps_alt"));
  m.relative_altitude_m = opt_of(j.at("rel_alt"));
  m.absolute_altitude_m = opt_of(j.at("abs_alt"));
  m.yaw_deg = opt_of(j.at("yaw"));
  m.pitch_deg = opt_of(j.at("pitch"));
  m.roll_deg = opt_of(j.at("roll"));
  m.yaw_source = j.at("yaw_source").get<std::string>();
  m.pitch_source = j.at("pitch_source").get<std::string>();
  m.roll_source = j.at("roll_source").get<std::string>();
  m.time = j.at("time").get<std::string>();
  m.focal_mm = opt_of(j.at("focal"));
  m.focal_35mm = opt_of(j.at("focal35"));
  m.width_px = j.at("w").get<int>();
  m.height_px = j.at("h").get<int>();
  m.make = j.at("make").get<std::string>();
  m.model = j.at("model").get<std::string>();
  return m;
}

// "<file>: <message>" without the file, which the skip record names already.
std::string reason(const std::string& message, const std::string& file) {
  const std::string prefix = file + ": ";
  return message.rfind(prefix, 0) == 0 ? message.substr(prefix.size()) : message;
}

// Reads files[first, last) in one child: per file either {"m": metadata} or {"error": why}.
// Sent as CBOR (binary JSON): no text escaping of file names.
std::string read_batch(const std::vector<std::string>& files, std::size_t first, std::size_t last) {
  json out = json::array();
  for (std::size_t k = first; k < last; ++k) {
    try {
      out.push_back(json{{"m", to_json(read_photo_metadata(files[k]))}});
    } catch (const std::exception& e) {
      out.push_back(json{{"error", reason(e.what(), files[k])}});
    }
  }
  const std::vector<std::uint8_t> bytes = json::to_cbor(out);
  return std::string(bytes.begin(), bytes.end());
}

// A batch's child may take this long (wall clock) before it counts as hung; one file alone less.
constexpr double kBatchSeconds = 60.0, kFileSeconds = 10.0;

void collect(const std::string& payload, const std::vector<std::string>& files, std::size_t first, PhotoReadResult& out) {
  const json j = json::from_cbor(payload);
  for (std::size_t k = 0; k < j.size(); ++k) {
    if (j[k].contains("error"))
      out.skipped.push_back({files[first + k], "unreadable", "unreadable: " + j[k]["error"].get<std::string>()});
    else out.photos.push_back(from_json(j[k]["m"]));
  }
}

}  // namespace

PhotoReadResult read_photo_files(const std::vector<std::string>& files) {
  PhotoReadResult out;
  detail::init_photo_reader();
  for (std::size_t first = 0; first < files.size(); first += kPhotoBatch) {
    const std::size_t last = std::min(files.size(), first + kPhotoBatch);
    try {
      collect(run_isolated([&] { return read_batch(files, first, last); }, files[first], "exiv2", {0, kBatchSeconds}), files,
              first, out);
      continue;
    } catch (const Error&) {
      // The child crashed or hung on one of these files: read them again one per child.
    }
    for (std::size_t k = first; k < last; ++k) {
      try {
        collect(run_isolated([&] { return read_batch(files, k, k + 1); }, files[k], "exiv2", {0, kFileSeconds}), files, k, out);
      } catch (const Error& e) {
        out.skipped.push_back({files[k], "unreadable", "unreadable: " + reason(e.what(), files[k])});
      }
    }
  }
  return out;
}

}  // namespace vantage::io
