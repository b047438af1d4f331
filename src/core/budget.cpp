#include "vantage/core/budget.hpp"

#include <unistd.h>

#include <cstddef>  // defines __GLIBC__ (through features.h) for the test below
#if defined(__GLIBC__)
#include <malloc.h>
#endif

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>

#include "vantage/core/error.hpp"
#include "vantage/core/process_memory.hpp"

namespace vantage {

std::size_t physical_memory_bytes() {
  const long pages = ::sysconf(_SC_PHYS_PAGES), page = ::sysconf(_SC_PAGESIZE);
  if (pages <= 0 || page <= 0) return std::size_t(4) << 30;  // unknown: assume a small 4 GB machine
  return static_cast<std::size_t>(pages) * static_cast<std::size_t>(page);
}

std::size_t default_memory_bytes() {
  return static_cast<std::size_t>(kDefaultMemoryShare * static_cast<double>(physical_memory_bytes()));
}

void release_free_memory() {
#if defined(__GLIBC__)
  ::malloc_trim(0);
#endif
}

void Budget::check_memory(double bytes, const std::string& what) const {
  const double budget = static_cast<double>(memory_bytes());
  // Small requests are not worth a /proc read.
  if (bytes < 0.01 * budget && std::isfinite(bytes)) return;
  const double in_use = static_cast<double>(resident_memory_bytes());
  if (std::isfinite(bytes) && bytes + in_use <= budget) return;
  std::string msg = what + " needs " + (std::isfinite(bytes) ? size_text(bytes) : std::string("unbounded")) + " of memory";
  if (in_use > 0.05 * budget) msg += " (" + size_text(in_use) + " already in use)";
  msg += "; `max_memory` is " + size_text(budget);
  throw Error(ErrorCategory::kInput, msg);
}

std::size_t parse_size(const std::string& text, const std::string& option) {
  const auto bad = [&]() -> std::size_t {
    throw_usage_error(option + " must be a size such as 500M or 4G (got '" + text.substr(0, 40) + "')");
  };
  if (text.empty()) return bad();
  std::size_t used = 0;
  double v = 0.0;
  try {
    v = std::stod(text, &used);
  } catch (const std::exception&) {
    return bad();
  }
  std::string unit = text.substr(used);
  if (!unit.empty() && (unit.back() == 'B' || unit.back() == 'b') && unit.size() == 2) unit.pop_back();
  double mult = 1.0;
  if (unit.empty()) mult = 1.0;
  else if (unit == "K" || unit == "k") mult = 1024.0;
  else if (unit == "M" || unit == "m") mult = 1024.0 * 1024.0;
  else if (unit == "G" || unit == "g") mult = 1024.0 * 1024.0 * 1024.0;
  else if (unit == "T" || unit == "t") mult = 1024.0 * 1024.0 * 1024.0 * 1024.0;
  else return bad();
  const double bytes = v * mult;
  if (!std::isfinite(bytes) || bytes < 0.0 || bytes > 1e18) return bad();
  if (bytes < 1024.0 * 1024.0) throw_usage_error(option + " must be at least 1M (got '" + text.substr(0, 40) + "')");
  return static_cast<std::size_t>(bytes);
}

std::string size_text(double bytes) {
  static const char* units[] = {"B", "KB", "MB", "GB", "TB", "PB", "EB"};
  if (!(bytes < 1e20)) return "more than 10 EB";  // sizes from input can be 1e300 or NaN
  int u = 0;
  while (bytes >= 1024.0 && u < 6) bytes /= 1024.0, ++u;
  char buf[64];
  std::snprintf(buf, sizeof buf, u == 0 ? "%.0f %s" : bytes < 10.0 ? "%.1f %s" : "%.0f %s", bytes, units[u]);
  return buf;
}

Budget::Budget(double seconds, double finish_seconds, std::size_t memory_bytes) : s_(std::make_shared<State>()) {
  s_->memory_bytes = memory_bytes;
  if (!(seconds > 0.0) || !std::isfinite(seconds)) return;
  const long long budget = static_cast<long long>(seconds * 1e9);
  const long long finish =
      std::isfinite(finish_seconds) && finish_seconds > 0.0 ? static_cast<long long>(finish_seconds * 1e9) : 0;
  const long long now = now_ns();
  s_->budget_ns = budget;
  s_->deadline_ns.store(now + budget);
  s_->hard_deadline_ns.store(now + budget + finish);
}

long long Budget::now_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

void Budget::cancel() const {
  if (!s_) return;
  s_->cancelled.store(true);
  // Both deadlines to the past: every check then sees the cancel with the one clock read it makes.
  s_->deadline_ns.store(std::numeric_limits<long long>::min());
  s_->hard_deadline_ns.store(std::numeric_limits<long long>::min());
}

bool Budget::cancelled() const { return s_ && s_->cancelled.load(); }

double Budget::seconds() const { return s_ ? static_cast<double>(s_->budget_ns) * 1e-9 : 0.0; }

double Budget::seconds_left() const {
  if (!s_) return std::numeric_limits<double>::infinity();
  if (cancelled()) return 0.0;
  const long long d = s_->deadline_ns.load(std::memory_order_relaxed);
  if (d == kNever) return std::numeric_limits<double>::infinity();
  return static_cast<double>(d - now_ns()) * 1e-9;
}

bool Budget::record_stop() const {
  if (s_->stops.fetch_add(1) == 0 && !s_->cancelled.load()) {
    // The best result so far still has to be audited and written: one more budget for that.
    const long long finish = s_->deadline_ns.load() + s_->budget_ns;
    long long hard = s_->hard_deadline_ns.load();
    while (hard < finish && !s_->hard_deadline_ns.compare_exchange_weak(hard, finish)) {
    }
  }
  return true;
}

void Budget::throw_stopped(const char* what) const {
  // kInput, as check_memory's refusals: the input needs more than the budget (exit 2).
  if (cancelled()) throw Error(ErrorCategory::kInput, std::string("cancelled: ") + what + " did not finish; nothing was written");
  char seconds_text[32];
  std::snprintf(seconds_text, sizeof seconds_text, "%g", seconds());
  throw Error(ErrorCategory::kInput, std::string("stopped at `max_seconds` ") + seconds_text + ": " + what +
                                         " did not finish; nothing was written (raise `max_seconds`)");
}

std::size_t Budget::memory_bytes() const { return memory_given() ? s_->memory_bytes : default_memory_bytes(); }

}  // namespace vantage
