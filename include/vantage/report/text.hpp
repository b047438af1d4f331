#pragma once
/// Numbers as text for titles and messages, the same everywhere.
#include <string>

namespace vantage::report {

/// A coverage fraction as "97.6 %"; never rounds a shortfall up to "100.0 %".
std::string percent_text(double fraction);
/// An area as "812.5 m2", or "1.234 km2" from one square kilometre up.
std::string area_text(double m2);

}  // namespace vantage::report
