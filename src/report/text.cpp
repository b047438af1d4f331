#include "vantage/report/text.hpp"

#include <fmt/format.h>

#include <algorithm>

namespace vantage::report {

std::string percent_text(double fraction) {
  const double p = 100.0 * fraction;
  if (fraction < 1.0 && p >= 99.95) return fmt::format("{:.2f} %", std::min(p, 99.99));
  return fmt::format("{:.1f} %", p);
}

std::string area_text(double m2) { return m2 >= 1e6 ? fmt::format("{:.3f} km2", m2 / 1e6) : fmt::format("{:.1f} m2", m2); }

}  // namespace vantage::report
