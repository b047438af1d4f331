// Local CSV: x,y,z[,yaw] in the input's local frame (metres; yaw in degrees clockwise from
// north). A header row is optional; '#' lines are comments.
#include <sstream>

#include "io/flight_plan/formats.hpp"
#include "io/input_text.hpp"
#include "vantage/core/error.hpp"

namespace vantage::io::detail {

FlightPlan read_local_csv(const std::string& path, const std::string& text) {
  const auto lines = lines_of(strip_bom(text));
  FlightPlan plan;
  std::size_t index[4] = {0, 1, 2, 3};  // x, y, z, yaw columns
  bool has_yaw_column = true;
  bool first = true;
  for (std::size_t n = 0; n < lines.size(); ++n) {
    const long line = static_cast<long>(n + 1);
    const auto row = trim(lines[n]);
    if (row.empty() || row.front() == '#') continue;
    const auto fields = split(row, ',');
    double probe = 0;
    if (first && !parse_number(fields[0], probe)) {
      // Header: map x, y, z, yaw by name.
      const char* names[4] = {"x", "y", "z", "yaw"};
      for (int k = 0; k < 4; ++k) {
        std::size_t c = 0;
        while (c < fields.size() && to_lower(trim(fields[c])) != names[k]) ++c;
        if (c == fields.size() && k < 3)
          throw_input_error(path, line, std::string("header has no column '") + names[k] + "'");
        index[k] = c;
      }
      has_yaw_column = index[3] < fields.size();
      first = false;
      continue;
    }
    first = false;
    if (fields.size() < 3)
      throw_input_error(path, line, "expected x,y,z[,yaw], found " + std::to_string(fields.size()) + " columns");
    PlanItem item;
    item.position = PositionKind::kLocal;
    item.frame = AltitudeFrame::kLocal;
    double v[3];
    const char* names[3] = {"x", "y", "z"};
    for (int k = 0; k < 3; ++k) {
      if (index[k] >= fields.size() || !parse_number(fields[index[k]], v[k])) {
        throw_input_error(path, line, std::string(names[k]) + " is missing or not a number");
      }
    }
    item.x_m = v[0];
    item.y_m = v[1];
    item.altitude_m = v[2];
    if (has_yaw_column && index[3] < fields.size() && !trim(fields[index[3]]).empty()) {
      double yaw = 0;
      if (!parse_number(fields[index[3]], yaw)) throw_input_error(path, line, "yaw is not a number");
      item.yaw_deg = yaw;
    }
    item.source_location = "line " + std::to_string(line);
    plan.items.push_back(std::move(item));
  }
  return plan;
}

std::string write_local_csv(const FlightPlan& plan) {
  std::ostringstream out;
  out << "x,y,z,yaw\n";
  for (const PlanItem& item : plan.items) {
    if (!item.has_position()) continue;
    out << format_number(item.x_m) << ',' << format_number(item.y_m) << ',' << format_number(item.altitude_m) << ',';
    if (item.yaw_deg) out << format_number(*item.yaw_deg);
    out << '\n';
  }
  return out.str();
}

}  // namespace vantage::io::detail
