#pragma once
/// Resource budgets: the time a call may take (--max-seconds), its cancel flag and the memory it
/// may use (--max-memory) are one Budget value passed to each long call; nothing in the library
/// reads a process-wide budget. Thread-safe reads.
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <memory>
#include <string>

namespace vantage {

/// Physical RAM of the machine, bytes (sysconf). O(1).
std::size_t physical_memory_bytes();

/// Share of physical RAM a call may use when its budget sets no memory limit: the rest is left to
/// the OS and other work.
inline constexpr double kDefaultMemoryShare = 0.75;
/// kDefaultMemoryShare of physical_memory_bytes(). O(1).
std::size_t default_memory_bytes();

/// Gives the allocator's free memory back to the OS (glibc malloc_trim; nothing elsewhere), so
/// that resident_memory_bytes() counts what is in use after a large phase frees its buffers
/// (glibc keeps them mapped once its mmap threshold has grown). Costs a walk of the free lists.
void release_free_memory();

/// Parses a size: "500M", "4G", "1.5G", "64K", "123456" (bytes); K/M/G/T are powers of 1024.
/// Throws a usage error naming `option` for anything else or a size below 1 MB.
std::size_t parse_size(const std::string& text, const std::string& option);

/// "4.2 GB", "512 MB", "12 KB", "100 B" (powers of 1024).
std::string size_text(double bytes);

/// The budget of one long call: a wall-clock deadline, a memory limit and a cancel flag, passed
/// in as an argument (or a field of the call's options) — nothing in the library reads a
/// process-wide time budget, so two calls may run under two budgets and one may be cancelled
/// while the other finishes. A value type: copies share one state (the deadlines, the cancel
/// flag, whether a loop stopped at it), so the budget handed to a call is the one another
/// thread cancels. The default budget is unlimited and costs one null test per check.
/// Thread-safe: any copy may be checked or cancelled from any thread.
class Budget {
 public:
  /// Unlimited: no deadline, no memory limit of its own, cannot be cancelled.
  Budget() = default;
  /// `seconds` from now (0 or non-finite: no deadline); `finish_seconds` is extra time granted
  /// from the start to the work that finishes a best-so-far result (optimize: its probes may
  /// straddle the budget and its final audits come after it); `memory_bytes` the memory limit
  /// (0: default_memory_bytes(), the limit not given). Always cancellable.
  explicit Budget(double seconds, double finish_seconds = 0.0, std::size_t memory_bytes = 0);
  /// A budget with no deadline that another thread may cancel().
  static Budget cancellable() { return Budget(0.0); }

  /// Stops every call holding a copy: loops with a best-so-far result end at their next check
  /// (spent()), work without one throws at its next check(). No effect on the unlimited budget.
  void cancel() const;
  bool cancelled() const;

  /// The deadline as set, seconds (0 = none).
  double seconds() const;
  /// Seconds left (+infinity without a deadline, 0 once cancelled). One clock read.
  double seconds_left() const;
  /// For loops that can stop with their best result so far (set cover, 2-opt, SOM, …): true
  /// once the deadline has passed or the budget was cancelled. The first true grants the rest
  /// of the work one more budget to finish that result (its audit and files), so the whole run
  /// stops within 2× the budget, and counts a stop (stops()). One clock read: cheap per outer
  /// iteration.
  bool spent() const {
    if (!s_) return false;
    return now_ns() >= s_->deadline_ns.load(std::memory_order_relaxed) && record_stop();
  }
  /// How many times spent() returned true: a call compares it before and after to tell a
  /// result cut short (stopped_at_budget) from a finished one.
  std::uint64_t stops() const { return s_ ? s_->stops.load(std::memory_order_relaxed) : 0; }
  /// True when some loop stopped at this budget.
  bool stopped() const { return stops() > 0; }
  /// True once past the deadline for work without a best-so-far result (the budget, or the
  /// finishing time granted above) or cancelled: for work that can only be cancelled by a
  /// callback (Embree's BVH build) and must not throw there.
  bool exceeded() const { return s_ && now_ns() >= s_->hard_deadline_ns.load(std::memory_order_relaxed); }
  /// For work that has no result before it ends (the visibility kernel, a lattice, a trace):
  /// throws vantage::Error (kInput, exit 2) "stopped at --max-seconds S: <what> did not finish;
  /// …" (or "cancelled: <what> did not finish") once exceeded(). One clock read: call it between
  /// cameras, tiles or rows, not per ray.
  void check(const char* what) const {
    if (exceeded()) throw_stopped(what);
  }

  /// The memory limit, bytes: the one given, else default_memory_bytes() (also for the unlimited
  /// budget: memory is finite).
  std::size_t memory_bytes() const;
  /// True when a memory limit was given (--max-memory), false while it is the default share of
  /// RAM: work with its own limit relative to the input (the mesh import) then defers to it.
  bool memory_given() const { return s_ && s_->memory_bytes != 0; }
  /// Refuses an allocation of `bytes` (may be a double: sizes from input overflow size_t) for
  /// `what` when it and the memory already resident exceed memory_bytes(): throws
  /// vantage::Error (kInput) "<what> needs 4.2 GB of memory; `max_memory` is 500 MB". O(1).
  void check_memory(double bytes, const std::string& what) const;

 private:
  struct State {
    std::atomic<long long> deadline_ns{kNever};       // steady-clock ns; best-so-far loops stop here
    std::atomic<long long> hard_deadline_ns{kNever};  // >= deadline_ns; work without a result stops here
    long long budget_ns = 0;                          // the budget as set; 0 = none
    std::size_t memory_bytes = 0;
    std::atomic<std::uint64_t> stops{0};
    std::atomic<bool> cancelled{false};
  };
  static constexpr long long kNever = std::numeric_limits<long long>::max();
  static long long now_ns();
  bool record_stop() const;
  [[noreturn]] void throw_stopped(const char* what) const;
  std::shared_ptr<State> s_;
};

}  // namespace vantage
