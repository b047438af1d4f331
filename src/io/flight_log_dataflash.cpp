// ArduPilot DataFlash logs (ardupilot.org "Downloading and Analyzing Data Logs"; the layout in
// libraries/AP_Logger/LogStructure.h): messages of a 3-byte header (A3 95, type) and a packed
// body, each type described by a FMT record in the log itself (name, format characters, field
// labels). The camera's events are CAM messages (the feedback of the shutter, or the trigger
// where there is none) and TRIG messages (the trigger). Mission Planner's text `.log` holds the
// same records as comma-separated lines with the values already scaled.
#include <cmath>
#include <map>
#include <optional>
#include <string>

#include <fmt/format.h>

#include "flight_log_readers.hpp"
#include "input_text.hpp"
#include "vantage/core/error.hpp"

namespace vantage::io::detail {
namespace {

constexpr std::uint8_t kHead0 = 0xA3, kHead1 = 0x95, kFmtType = 0x80;
constexpr std::size_t kFmtLength = 89;  // 3 + type, length, name[4], format[16], labels[64]

// Bytes of one format character and its scale to physical units (LogStructure.h's table).
struct FieldType {
  std::size_t bytes;
  double scale;
};
std::optional<FieldType> field_type(char c) {
  switch (c) {
    case 'b':
    case 'B':
    case 'M': return FieldType{1, 1};
    case 'h':
    case 'H': return FieldType{2, 1};
    case 'g': return FieldType{2, 1};  // IEEE half
    case 'i':
    case 'I':
    case 'f': return FieldType{4, 1};
    case 'd':
    case 'q':
    case 'Q': return FieldType{8, 1};
    case 'c':
    case 'C': return FieldType{2, 0.01};
    case 'e':
    case 'E': return FieldType{4, 0.01};
    case 'L': return FieldType{4, 1e-7};
    case 'n': return FieldType{4, 1};
    case 'N': return FieldType{16, 1};
    case 'Z': return FieldType{64, 1};
    case 'a': return FieldType{64, 1};
    default: return std::nullopt;
  }
}

double half_to_double(std::uint16_t h) {
  const int e = (h >> 10) & 0x1F, m = h & 0x3FF;
  const double s = (h & 0x8000) ? -1.0 : 1.0;
  if (e == 0) return s * std::ldexp(m, -24);
  if (e == 31) return m == 0 ? s * INFINITY : NAN;
  return s * std::ldexp(m + 1024, e - 25);
}

double field_value(char c, const std::uint8_t* p, double scale) {
  double v = 0;
  switch (c) {
    case 'b': v = load_le<std::int8_t>(p); break;
    case 'B':
    case 'M': v = load_le<std::uint8_t>(p); break;
    case 'h':
    case 'c': v = load_le<std::int16_t>(p); break;
    case 'H':
    case 'C': v = load_le<std::uint16_t>(p); break;
    case 'g': v = half_to_double(load_le<std::uint16_t>(p)); break;
    case 'i':
    case 'e':
    case 'L': v = load_le<std::int32_t>(p); break;
    case 'I':
    case 'E': v = load_le<std::uint32_t>(p); break;
    case 'f': v = load_le<float>(p); break;
    case 'd': v = load_le<double>(p); break;
    case 'q': v = static_cast<double>(load_le<std::int64_t>(p)); break;
    case 'Q': v = static_cast<double>(load_le<std::uint64_t>(p)); break;
    default: return NAN;  // strings and arrays: no number
  }
  return v * scale;
}

std::string fixed_string(const std::uint8_t* p, std::size_t n) {
  std::string s(reinterpret_cast<const char*>(p), n);
  s.resize(s.find('\0') == std::string::npos ? n : s.find('\0'));
  return s;
}

// One message type as its FMT describes it.
struct Format {
  std::string name, chars;
  std::vector<std::string> labels;
  std::vector<std::size_t> offsets;  // of each field in the message, header included
  std::size_t length = 0;
  std::uint64_t fmt_offset = 0;
};

// The labels of a FMT, comma-separated.
std::vector<std::string> labels_of(std::string_view s) {
  std::vector<std::string> out;
  for (const auto f : split(s, ',')) out.emplace_back(trim(f));
  if (out.size() == 1 && out[0].empty()) out.clear();
  return out;
}

// The camera-event fields a message has, by label: CAM and TRIG name the vehicle's attitude
// R/P/Y since ArduPilot 4.1 and Roll/Pitch/Yaw before.
struct EventFields {
  std::map<std::string, double> v;
  std::optional<double> get(std::initializer_list<const char*> names) const {
    for (const char* n : names)
      if (auto it = v.find(n); it != v.end() && std::isfinite(it->second)) return it->second;
    return std::nullopt;
  }
};

// A CAM/TRIG event as a photo position, or why it is none.
void add_event(CameraLog& log, const std::string& path, const std::string& name, const EventFields& f, const std::string& where,
               std::size_t serial) {
  const auto lat = f.get({"Lat"}), lon = f.get({"Lng", "Lon"});
  const auto img = f.get({"Img"}), inst = f.get({"I"});
  PhotoMetadata m;
  m.file = fmt::format("{}#{}{}{}", path, name, inst ? fmt::format("{}-", *inst) : "",
                       img ? fmt::format("{}", *img) : fmt::format("{}", serial));
  m.source = where;
  if (const auto week = f.get({"GPSWeek"}), ms = f.get({"GPSTime"}); week && ms && *week > 0)
    m.time = utc_of_gps_time(static_cast<int>(*week), *ms / 1000.0);
  if (!lat || !lon || (*lat == 0 && *lon == 0)) {
    log.skipped.push_back({m.file, "no GPS", "no GPS position: " + name + " Lat/Lng are 0 (no fix when the camera fired)"});
    return;
  }
  m.xy = Vec2(*lon, *lat);
  m.gps_altitude_m = f.get({"Alt"});
  m.relative_altitude_m = f.get({"RelAlt"});
  m.absolute_altitude_m = f.get({"GPSAlt"});
  if (const auto yaw = f.get({"Y", "Yaw"})) {
    m.yaw_deg = *yaw;
    m.yaw_source = name + ".Y (the vehicle's heading)";
  }
  log.events.push_back(std::move(m));
}

void finish(CameraLog& log, const std::string& path, std::size_t cams, std::size_t trigs) {
  const bool cam = cams > 0;
  if (!cam && trigs == 0) throw_input_error(path, 0, "the log has no CAM or TRIG message: no camera event was logged");
  if (cam && trigs > 0) {
    // TRIG is the command, CAM the shutter's feedback (or the command where there is no feedback
    // pin): the same photos twice. CAM is what was taken.
    std::erase_if(log.events, [](const PhotoMetadata& m) { return m.file.find("#TRIG") != std::string::npos; });
    std::erase_if(log.skipped, [](const PhotoSkip& s) { return s.file.find("#TRIG") != std::string::npos; });
  }
  log.notes.push_back(
      fmt::format("camera events: {} {} message(s) of {}{}", cam ? cams : trigs, cam ? "CAM" : "TRIG", path,
                  cam && trigs > 0 ? fmt::format(" ({} TRIG left out: the same shots' trigger commands)", trigs) : ""));
  log.notes.push_back(
      "DataFlash altitudes: Alt (the autopilot's, m above sea level) for --photo-altitude gps, RelAlt (above home) "
      "for relative, GPSAlt (the receiver's) for absolute; no geoid offset applied");
  log.notes.push_back(
      "DataFlash attitude: CAM/TRIG log the vehicle's roll, pitch and yaw, not the camera's: the yaw is taken as "
      "the camera's, its pitch is --gimbal-pitch (default nadir)");
}

}  // namespace

CameraLog read_dataflash_bin(const std::string& path) {
  CameraLog log;
  log.format = "DataFlash";
  ByteStream in(path, "the DataFlash log");
  std::map<std::uint8_t, Format> formats;
  std::uint64_t skipped_bytes = 0, truncated_at = 0;
  std::size_t cams = 0, trigs = 0;
  while (in.need(3)) {
    const std::uint8_t* h = in.data();
    if (h[0] != kHead0 || h[1] != kHead1) {
      // Between messages only after corruption (a flash write lost); pymavlink resynchronises
      // the same way, byte by byte, and so do we, saying how much was passed over.
      in.skip(1), ++skipped_bytes;
      continue;
    }
    const std::uint8_t type = h[2];
    if (type == kFmtType) {
      const std::uint64_t at = in.offset();
      if (!in.need(kFmtLength)) {
        truncated_at = at;
        break;
      }
      const std::uint8_t* p = in.data();
      Format f;
      f.fmt_offset = at;
      const std::uint8_t described = p[3];
      f.length = p[4];
      f.name = fixed_string(p + 5, 4);
      f.chars = fixed_string(p + 9, 16);
      f.labels = labels_of(fixed_string(p + 25, 64));
      std::size_t off = 3;
      for (const char c : f.chars) {
        const auto t = field_type(c);
        if (!t)
          throw_input_error(path, 0,
                            fmt::format("byte {}: FMT of {}: format character '{}' is none of DataFlash's", at, f.name, c));
        f.offsets.push_back(off);
        off += t->bytes;
      }
      if (off != f.length)
        throw_input_error(path, 0,
                          fmt::format("byte {}: FMT of {}: its fields ('{}') take {} bytes, the record says {}", at, f.name,
                                      f.chars, off, f.length));
      if (f.labels.size() != f.chars.size())
        throw_input_error(
            path, 0, fmt::format("byte {}: FMT of {}: {} labels for {} fields", at, f.name, f.labels.size(), f.chars.size()));
      formats[described] = std::move(f);
      in.skip(kFmtLength);
      continue;
    }
    const auto it = formats.find(type);
    if (it == formats.end()) {
      in.skip(1), ++skipped_bytes;
      continue;
    }
    const Format& f = it->second;
    const std::uint64_t at = in.offset();
    if (!in.need(f.length)) {
      truncated_at = at;
      break;
    }
    if (f.name == "CAM" || f.name == "TRIG") {
      EventFields e;
      for (std::size_t k = 0; k < f.chars.size(); ++k) {
        const double v = field_value(f.chars[k], in.data() + f.offsets[k], field_type(f.chars[k])->scale);
        if (f.chars[k] != 'n' && f.chars[k] != 'N' && f.chars[k] != 'Z' && f.chars[k] != 'a' && !std::isfinite(v))
          throw_input_error(path, 0, fmt::format("byte {}: {} field {} is not a finite number", at, f.name, f.labels[k]));
        e.v[f.labels[k]] = v;
      }
      const std::size_t serial = f.name == "CAM" ? ++cams : ++trigs;
      add_event(log, path, f.name, e, fmt::format("dataflash:{}@{}", f.name, at), serial);
    }
    in.skip(f.length);
  }
  if (in.available() > 0 && truncated_at == 0) truncated_at = in.offset();
  if (truncated_at > 0)
    log.notes.push_back(
        fmt::format("the log ends inside a message at byte {} (cut short, as when power is lost): the events "
                    "before it are read",
                    truncated_at));
  if (skipped_bytes > 0)
    log.notes.push_back(fmt::format("{} byte(s) of the log held no message (corrupted) and were passed over", skipped_bytes));
  finish(log, path, cams, trigs);
  return log;
}

CameraLog read_dataflash_text(const std::string& path) {
  CameraLog log;
  log.format = "DataFlash text";
  const std::string text = read_file_bytes(path, "the DataFlash text log");
  const auto lines = lines_of(strip_bom(text));
  std::map<std::string, std::vector<std::string>> labels;
  std::size_t cams = 0, trigs = 0;
  for (std::size_t k = 0; k < lines.size(); ++k) {
    const long line = static_cast<long>(k) + 1;
    const std::string_view l = trim(lines[k]);
    if (l.empty()) continue;
    const auto f = split(l, ',');
    const std::string name(trim(f[0]));
    if (name == "FMT") {
      // FMT, type, length, name, format, label, label, …
      if (f.size() < 5) throw_input_error(path, line, "FMT line: expected FMT, type, length, name, format, labels");
      std::vector<std::string> ls;
      for (std::size_t j = 5; j < f.size(); ++j) ls.emplace_back(trim(f[j]));
      labels[std::string(trim(f[3]))] = std::move(ls);
      continue;
    }
    if (name != "CAM" && name != "TRIG") continue;
    const auto it = labels.find(name);
    if (it == labels.end()) throw_input_error(path, line, name + " before its FMT line: its fields are unnamed");
    if (f.size() - 1 != it->second.size())
      throw_input_error(path, line, fmt::format("{} has {} values, its FMT {} fields", name, f.size() - 1, it->second.size()));
    EventFields e;
    for (std::size_t j = 1; j < f.size(); ++j) {
      double v = 0;
      if (!parse_number(trim(f[j]), v) || !std::isfinite(v))
        throw_input_error(path, line, fmt::format("{} field {} is not a number: '{}'", name, it->second[j - 1], trim(f[j])));
      e.v[it->second[j - 1]] = v;
    }
    const std::size_t serial = name == "CAM" ? ++cams : ++trigs;
    add_event(log, path, name, e, fmt::format("dataflash:{}:{}", name, line), serial);
  }
  finish(log, path, cams, trigs);
  return log;
}

}  // namespace vantage::io::detail
