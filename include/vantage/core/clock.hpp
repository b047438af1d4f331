#pragma once
// Wall-clock intervals: the one definition of the `seconds` the result files and logs report.
#include <chrono>

namespace vantage {

/// Wall seconds from `t0` to now on the steady clock (monotonic: never negative). Thread-safe.
inline double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace vantage
