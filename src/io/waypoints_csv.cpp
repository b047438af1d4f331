#include "vantage/io/waypoints_csv.hpp"

#include <cctype>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "vantage/core/error.hpp"
#include "vantage/io/atomic_file.hpp"

namespace vantage::io {

namespace {
std::vector<std::string> split_fields(const std::string& line) {
  std::vector<std::string> out;
  std::string cur;
  for (char ch : line) {
    if (ch == ',' || ch == ';' || ch == '\t') {
      out.push_back(cur);
      cur.clear();
    } else if (ch != '\r') {
      cur += ch;
    }
  }
  out.push_back(cur);
  for (auto& f : out) {
    const auto b = f.find_first_not_of(' ');
    const auto e = f.find_last_not_of(' ');
    f = b == std::string::npos ? std::string() : f.substr(b, e - b + 1);
  }
  return out;
}

bool parse_number(const std::string& s, double& v) {
  if (s.empty()) return false;
  char* end = nullptr;
  v = std::strtod(s.c_str(), &end);
  return end != nullptr && *end == '\0';
}
}  // namespace

std::vector<Waypoint> read_waypoints_csv(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw_io_error(path, "cannot open waypoint file");
  std::vector<Waypoint> out;
  std::string line;
  long lineno = 0;
  bool header_allowed = true;
  while (std::getline(in, line)) {
    ++lineno;
    const auto first = line.find_first_not_of(" \t\r");
    if (first == std::string::npos || line[first] == '#') continue;
    const auto f = split_fields(line);
    double v[4] = {0, 0, 0, 0};
    bool numeric = f.size() >= 3;
    for (std::size_t k = 0; k < f.size() && k < 4 && numeric; ++k) numeric = parse_number(f[k], v[k]);
    if (!numeric) {
      // One header line (x,y,z…) before the first row is fine; any other text is an error.
      const bool looks_header = !f.empty() && !f[0].empty() && std::isalpha(static_cast<unsigned char>(f[0][0]));
      if (header_allowed && looks_header) {
        header_allowed = false;
        continue;
      }
      throw_input_error(path, lineno, "expected x,y,z[,yaw] numbers, got \"" + line + "\"");
    }
    if (f.size() > 4) throw_input_error(path, lineno, "too many fields (expected x,y,z[,yaw])");
    for (std::size_t k = 0; k < f.size(); ++k)
      if (!std::isfinite(v[k])) throw_input_error(path, lineno, "value is not finite");
    header_allowed = false;
    Waypoint w;
    w.position = Vec3(v[0], v[1], v[2]);
    if (f.size() == 4) w.yaw_deg = v[3];
    out.push_back(w);
  }
  if (out.empty()) throw_input_error(path, 0, "no waypoints in file");
  return out;
}

void write_waypoints_csv(const std::string& path, const std::vector<Waypoint>& wps) {
  bool any_yaw = false;
  for (const auto& w : wps) any_yaw = any_yaw || w.yaw_deg.has_value();
  write_file_atomically(path, [&](std::ostream& out) {
    out << (any_yaw ? "x,y,z,yaw\n" : "x,y,z\n");
    char buf[160];
    for (const auto& w : wps) {
      int n = std::snprintf(buf, sizeof buf, "%.3f,%.3f,%.3f", w.position.x(), w.position.y(), w.position.z());
      out.write(buf, n);
      if (any_yaw) {
        n = std::snprintf(buf, sizeof buf, ",%.2f", w.yaw_deg.value_or(0.0));
        out.write(buf, n);
      }
      out << '\n';
    }
  });
}

}  // namespace vantage::io
