// PX4 ULog (docs.px4.io, "ULog File Format"): a 16-byte header (magic, version, start time),
// then messages of a 3-byte header (uint16 size, uint8 type) and `size` bytes. Format messages
// ('F') describe each topic as "name:type field;type field;…" (packed: padding is explicit);
// 'A' subscribes a message id to a topic; 'D' carries one sample of it. The camera's events are
// the topic camera_capture: lat, lon (degrees), alt (m above sea level), q (the camera's
// attitude, w x y z, NED), result (1 captured), timestamp_utc (µs since 1970).
#include <cmath>
#include <map>
#include <optional>
#include <string>

#include <fmt/format.h>

#include "flight_log_readers.hpp"
#include "vantage/core/error.hpp"

namespace vantage::io::detail {
namespace {

constexpr std::size_t kHeaderBytes = 16;
constexpr int kMaxNesting = 8;  // topics nest a few levels; more is a cycle or a hostile file

struct Field {
  std::string type, name;
  std::size_t count = 1;  // array length
};
struct Topic {
  std::vector<Field> fields;
};

std::size_t base_size(const std::string& t) {
  if (t == "int8_t" || t == "uint8_t" || t == "bool" || t == "char") return 1;
  if (t == "int16_t" || t == "uint16_t") return 2;
  if (t == "int32_t" || t == "uint32_t" || t == "float") return 4;
  if (t == "int64_t" || t == "uint64_t" || t == "double") return 8;
  return 0;
}

class ULogReader {
 public:
  explicit ULogReader(const std::string& path) : path_(path) {}

  std::size_t size_of(const std::string& topic, int depth, std::uint64_t at) const {
    if (depth > kMaxNesting) fail(at, "topic " + topic + " nests more than 8 levels deep (a cycle?)");
    const auto it = topics_.find(topic);
    if (it == topics_.end()) fail(at, "type " + topic + " has no format message");
    std::size_t n = 0;
    for (const Field& f : it->second.fields) {
      const std::size_t b = base_size(f.type);
      n += f.count * (b > 0 ? b : size_of(f.type, depth + 1, at));
    }
    return n;
  }

  void parse_format(std::string_view s, std::uint64_t at) {
    const std::size_t colon = s.find(':');
    if (colon == std::string_view::npos) fail(at, "format message without 'name:' ('" + std::string(s.substr(0, 40)) + "')");
    Topic t;
    std::string_view rest = s.substr(colon + 1);
    while (!rest.empty()) {
      const std::size_t semi = rest.find(';');
      const std::string_view item = rest.substr(0, semi);
      rest = semi == std::string_view::npos ? std::string_view{} : rest.substr(semi + 1);
      if (item.empty()) continue;
      const std::size_t sp = item.find(' ');
      if (sp == std::string_view::npos) fail(at, "format field '" + std::string(item) + "' has no type and name");
      Field f;
      f.type = std::string(item.substr(0, sp));
      f.name = std::string(item.substr(sp + 1));
      if (const std::size_t br = f.type.find('['); br != std::string::npos) {
        const std::string n = f.type.substr(br + 1, f.type.find(']') - br - 1);
        f.count = 0;
        for (const char c : n) {
          if (c < '0' || c > '9' || f.count > 65535) fail(at, "format field '" + std::string(item) + "': bad array length");
          f.count = f.count * 10 + static_cast<std::size_t>(c - '0');
        }
        f.type.resize(br);
      }
      t.fields.push_back(std::move(f));
    }
    topics_[std::string(s.substr(0, colon))] = std::move(t);
  }

  // Offsets of camera_capture's fields, computed once its format is known.
  struct Layout {
    std::size_t size = 0;
    std::map<std::string, std::pair<std::size_t, std::string>> at;  // name -> (offset, type)
  };
  const Layout& capture_layout(std::uint64_t at) {
    if (layout_) return *layout_;
    Layout l;
    const auto it = topics_.find("camera_capture");
    if (it == topics_.end()) fail(at, "camera_capture is subscribed but has no format message");
    for (const Field& f : it->second.fields) {
      const std::size_t b = base_size(f.type);
      l.at[f.name] = {l.size, f.type};
      l.size += f.count * (b > 0 ? b : size_of(f.type, 1, at));
    }
    for (const char* need : {"lat", "lon", "alt"})
      if (!l.at.count(need)) fail(at, std::string("camera_capture has no field '") + need + "'");
    layout_ = std::move(l);
    return *layout_;
  }

  [[noreturn]] void fail(std::uint64_t at, const std::string& what) const {
    throw_input_error(path_, 0, fmt::format("byte {}: {}", at, what));
  }

  std::map<std::string, Topic> topics_;
  std::map<std::uint16_t, std::string> subscribed_;  // msg_id -> topic
  std::optional<Layout> layout_;
  std::string path_;
};

double number_at(const std::uint8_t* p, const std::string& type) {
  if (type == "double") return load_le<double>(p);
  if (type == "float") return load_le<float>(p);
  if (type == "int8_t") return load_le<std::int8_t>(p);
  if (type == "uint8_t" || type == "bool") return load_le<std::uint8_t>(p);
  if (type == "int32_t") return load_le<std::int32_t>(p);
  if (type == "uint32_t") return load_le<std::uint32_t>(p);
  if (type == "uint64_t") return static_cast<double>(load_le<std::uint64_t>(p));
  if (type == "int64_t") return static_cast<double>(load_le<std::int64_t>(p));
  if (type == "int16_t") return load_le<std::int16_t>(p);
  if (type == "uint16_t") return load_le<std::uint16_t>(p);
  return NAN;
}

}  // namespace

CameraLog read_ulog(const std::string& path) {
  CameraLog log;
  log.format = "ULog";
  ByteStream in(path, "the ULog file");
  if (!in.need(kHeaderBytes)) throw_input_error(path, 0, "shorter than a ULog header (16 bytes)");
  in.skip(kHeaderBytes);
  ULogReader r(path);
  std::uint64_t truncated_at = 0;
  std::size_t serial = 0, low_pitch = 0;
  bool first = true;
  while (in.need(3)) {
    const std::uint64_t at = in.offset();
    const std::uint16_t size = load_le<std::uint16_t>(in.data());
    const char type = static_cast<char>(in.data()[2]);
    if (!in.need(3 + std::size_t{size})) {
      truncated_at = at;
      break;
    }
    const std::uint8_t* p = in.data() + 3;
    if (type == 'B' && first) {
      // Flag bits: a reader must refuse incompatible flags it does not know (bit 0 of byte 0,
      // appended data, it reads: the appended messages follow in the same stream).
      if (size < 16) r.fail(at, "flag-bits message shorter than 16 bytes");
      for (int k = 0; k < 8; ++k)
        if (p[8 + k] & (k == 0 ? 0xFE : 0xFF))
          r.fail(at, fmt::format("incompatible flag bits 0x{:02x} in byte {} that this reader does not know", p[8 + k], k));
    } else if (type == 'F') {
      r.parse_format(std::string_view(reinterpret_cast<const char*>(p), size), at);
    } else if (type == 'A') {
      if (size < 4) r.fail(at, "subscription message shorter than 4 bytes");
      r.subscribed_[load_le<std::uint16_t>(p + 1)] = std::string(reinterpret_cast<const char*>(p + 3), size - 3);
    } else if (type == 'D') {
      if (size < 2) r.fail(at, "data message shorter than its id");
      const auto sub = r.subscribed_.find(load_le<std::uint16_t>(p));
      if (sub == r.subscribed_.end())
        r.fail(at, fmt::format("data of message id {} that was never subscribed", load_le<std::uint16_t>(p)));
      if (sub->second == "camera_capture") {
        const auto& l = r.capture_layout(at);
        if (size - 2u < l.size) r.fail(at, fmt::format("camera_capture sample of {} bytes, its format {}", size - 2, l.size));
        const std::uint8_t* d = p + 2;
        auto get = [&](const char* name) -> std::optional<double> {
          const auto it = l.at.find(name);
          if (it == l.at.end()) return std::nullopt;
          return number_at(d + it->second.first, it->second.second);
        };
        ++serial;
        PhotoMetadata m;
        const auto seq = get("seq");
        m.file = fmt::format("{}#capture{}", path, seq ? static_cast<long long>(*seq) : static_cast<long long>(serial));
        m.source = fmt::format("ulog:camera_capture@{}", at);
        if (const auto t = get("timestamp_utc"); t && *t > 0) m.time = utc_of_unix_seconds(*t / 1e6);
        const double lat = *get("lat"), lon = *get("lon"), alt = *get("alt");
        const auto result = get("result");
        if (result && *result == 0) {
          log.skipped.push_back({m.file, "failed capture", "the camera reported the capture failed (camera_capture.result 0)"});
        } else if (!std::isfinite(lat) || !std::isfinite(lon) || (lat == 0 && lon == 0)) {
          log.skipped.push_back({m.file, "no GPS", "no GPS position: camera_capture lat/lon not set"});
        } else {
          if (!std::isfinite(alt)) r.fail(at, "camera_capture field alt is not a finite number");
          m.xy = Vec2(lon, lat);
          m.gps_altitude_m = alt;
          if (const auto it = l.at.find("q"); it != l.at.end() && it->second.second == "float") {
            const std::uint8_t* q = d + it->second.first;
            const double w = load_le<float>(q), x = load_le<float>(q + 4), y = load_le<float>(q + 8), z = load_le<float>(q + 12);
            const double n2 = w * w + x * x + y * y + z * z;
            if (std::isfinite(n2) && n2 > 0.25) {
              const Attitude a = attitude_of_quaternion(w, x, y, z);
              m.yaw_deg = a.yaw_deg, m.pitch_deg = a.pitch_deg, m.roll_deg = a.roll_deg;
              m.yaw_source = m.pitch_source = m.roll_source = "ulog camera_capture.q";
              if (std::fabs(a.pitch_deg) < 30) ++low_pitch;
            }
          }
          log.events.push_back(std::move(m));
        }
      }
    }
    first = false;
    in.skip(3 + std::size_t{size});
  }
  if (in.available() > 0 && truncated_at == 0) truncated_at = in.offset();
  if (truncated_at > 0)
    log.notes.push_back(
        fmt::format("the log ends inside a message at byte {} (cut short): the events before it are read", truncated_at));
  if (serial == 0) throw_input_error(path, 0, "the log has no camera_capture message: no camera event was logged");
  log.notes.push_back(fmt::format("camera events: {} camera_capture message(s) of {}", serial, path));
  log.notes.push_back(
      "ULog altitudes: camera_capture.alt, m above sea level, taken as the site's vertical datum (no geoid offset)");
  if (low_pitch > 0)
    log.notes.push_back(fmt::format(
        "{} capture(s) have a camera pitch within 30 deg of horizontal: PX4 logs the vehicle's attitude when there is no "
        "gimbal; give --gimbal-pitch for a fixed camera",
        low_pitch));
  return log;
}

}  // namespace vantage::io::detail
