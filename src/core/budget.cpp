#include "vantage/core/budget.hpp"

#include <unistd.h>

#include <cstddef>  // defines __GLIBC__ (through features.h) for the test below
#if defined(__GLIBC__)
#include <malloc.h>
#endif

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>

#include "vantage/core/error.hpp"
#include "vantage/core/process_memory.hpp"

namespace vantage {
namespace {
std::atomic<std::size_t> g_memory_budget{0};
// Deadline as steady-clock nanoseconds since its epoch; 0 = none.
std::atomic<long long> g_deadline_ns{0};
// Where work without a best-so-far result gives up (check_time_budget); >= g_deadline_ns.
std::atomic<long long> g_hard_deadline_ns{0};
std::atomic<long long> g_budget_ns{0};
// A best-so-far loop stopped at the budget (time_budget_spent() returned true).
std::atomic<bool> g_stopped{false};

long long now_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now().time_since_epoch()).count();
}
}  // namespace

std::size_t physical_memory_bytes() {
  const long pages = ::sysconf(_SC_PHYS_PAGES), page = ::sysconf(_SC_PAGESIZE);
  if (pages <= 0 || page <= 0) return std::size_t(4) << 30;  // unknown: assume a small 4 GB machine
  return static_cast<std::size_t>(pages) * static_cast<std::size_t>(page);
}

std::size_t memory_budget_bytes() {
  const std::size_t b = g_memory_budget.load(std::memory_order_relaxed);
  return b ? b : static_cast<std::size_t>(kDefaultMemoryShare * static_cast<double>(physical_memory_bytes()));
}

void set_memory_budget_bytes(std::size_t bytes) { g_memory_budget.store(bytes, std::memory_order_relaxed); }

bool memory_budget_given() { return g_memory_budget.load(std::memory_order_relaxed) != 0; }

void release_free_memory() {
#if defined(__GLIBC__)
  ::malloc_trim(0);
#endif
}

void check_memory(double bytes, const std::string& what) {
  const double budget = static_cast<double>(memory_budget_bytes());
  // Small requests are not worth a /proc read.
  if (bytes < 0.01 * budget && std::isfinite(bytes)) return;
  const double in_use = static_cast<double>(resident_memory_bytes());
  if (std::isfinite(bytes) && bytes + in_use <= budget) return;
  std::string msg = what + " needs " + (std::isfinite(bytes) ? size_text(bytes) : std::string("unbounded")) + " of memory";
  if (in_use > 0.05 * budget) msg += " (" + size_text(in_use) + " already in use)";
  msg += "; --max-memory is " + size_text(budget);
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

void set_time_budget_seconds(double seconds, double finish_seconds) {
  g_stopped.store(false);
  if (!(seconds > 0.0) || !std::isfinite(seconds)) {
    g_deadline_ns.store(0);
    g_hard_deadline_ns.store(0);
    g_budget_ns.store(0);
    return;
  }
  const long long budget = static_cast<long long>(seconds * 1e9);
  const long long finish = std::isfinite(finish_seconds) && finish_seconds > 0.0 ? static_cast<long long>(finish_seconds * 1e9) : 0;
  const long long now = now_ns();
  g_budget_ns.store(budget);
  g_deadline_ns.store(now + budget);
  g_hard_deadline_ns.store(now + budget + finish);
}

double time_budget_seconds() { return static_cast<double>(g_budget_ns.load()) * 1e-9; }

double seconds_left() {
  const long long d = g_deadline_ns.load(std::memory_order_relaxed);
  if (d == 0) return std::numeric_limits<double>::infinity();
  return static_cast<double>(d - now_ns()) * 1e-9;
}

bool time_budget_spent() {
  const long long d = g_deadline_ns.load(std::memory_order_relaxed);
  if (d == 0 || now_ns() < d) return false;
  if (!g_stopped.exchange(true)) {
    // The best result so far still has to be audited and written: one more budget for that.
    const long long finish = d + g_budget_ns.load();
    long long hard = g_hard_deadline_ns.load();
    while (hard < finish && !g_hard_deadline_ns.compare_exchange_weak(hard, finish)) {
    }
  }
  return true;
}

bool time_budget_stopped() { return g_stopped.load(); }

bool time_budget_exceeded() {
  const long long d = g_hard_deadline_ns.load(std::memory_order_relaxed);
  return d != 0 && now_ns() >= d;
}

void check_time_budget(const char* what) {
  const long long d = g_hard_deadline_ns.load(std::memory_order_relaxed);
  if (d == 0 || now_ns() < d) return;
  char seconds[32];
  std::snprintf(seconds, sizeof seconds, "%g", time_budget_seconds());
  // kInput, as check_memory's refusals: the input needs more than the budget (exit 2).
  throw Error(ErrorCategory::kInput, std::string("stopped at --max-seconds ") + seconds + ": " + what +
                                          " did not finish; nothing was written (raise --max-seconds)");
}

}  // namespace vantage
