#pragma once
/// Process-wide resource budgets: the memory a run may use (--max-memory) and the wall-clock
/// time it may take (--max-seconds). Set once by the CLI before work starts; read by every
/// allocation whose size comes from input and by every long loop. Thread-safe reads.
#include <cstddef>
#include <string>

namespace vantage {

/// Physical RAM of the machine, bytes (sysconf). O(1).
std::size_t physical_memory_bytes();

/// The memory budget, bytes. Default: kDefaultMemoryShare of physical RAM.
std::size_t memory_budget_bytes();
/// Sets the memory budget; 0 restores the default. Not meant to be changed while work runs.
void set_memory_budget_bytes(std::size_t bytes);
/// True when the budget was set (--max-memory), false while it is the default share of RAM: work
/// with its own limit relative to the input (the mesh import) then defers to the user's budget.
bool memory_budget_given();
/// Share of physical RAM a run may use by default: the rest is left to the OS and other work.
inline constexpr double kDefaultMemoryShare = 0.75;

/// Gives the allocator's free memory back to the OS (glibc malloc_trim; nothing elsewhere), so
/// that resident_memory_bytes() counts what is in use after a large phase frees its buffers
/// (glibc keeps them mapped once its mmap threshold has grown). Costs a walk of the free lists.
void release_free_memory();

/// Refuses an allocation of `bytes` (may be a double: sizes from input overflow size_t) for
/// `what` when it and the memory already resident exceed the budget: throws vantage::Error
/// (kInput) "<what> needs 4.2 GB of memory; --max-memory is 500 MB". O(1).
void check_memory(double bytes, const std::string& what);

/// Parses a size: "500M", "4G", "1.5G", "64K", "123456" (bytes); K/M/G/T are powers of 1024.
/// Throws a usage error naming `option` for anything else or a size below 1 MB.
std::size_t parse_size(const std::string& text, const std::string& option);

/// "4.2 GB", "512 MB", "12 KB", "100 B" (powers of 1024).
std::string size_text(double bytes);

/// Sets the wall-clock budget of the run, seconds from now; 0 = none. `finish_seconds` is extra
/// time granted from the start to the work that finishes a best-so-far result (optimize: its
/// probes may straddle the budget and its final audits come after it).
void set_time_budget_seconds(double seconds, double finish_seconds = 0.0);
/// The budget as set, seconds (0 = none).
double time_budget_seconds();
/// Seconds left of the run's budget (+infinity without one). One clock read.
double seconds_left();
/// True once the run's time budget is spent. For loops that can stop with their best result so
/// far (set cover, 2-opt, SOM, …): the first true also grants the rest of the run one more budget
/// to finish that result (its audit and files), so the whole run stops within 2× --max-seconds,
/// and records the stop for time_budget_stopped(). One clock read: cheap per outer iteration.
bool time_budget_spent();
/// True when a loop stopped early because of the budget (time_budget_spent() returned true).
bool time_budget_stopped();
/// For work that has no result before it ends (the visibility kernel, a lattice, a trace):
/// throws vantage::Error (kInput, exit 2) "stopped at --max-seconds S: <what> did not finish; …" once
/// the run is past its deadline (the budget, or the finishing time granted above). One clock
/// read: call it between cameras, tiles or rows, not per ray.
void check_time_budget(const char* what);
/// True once the run is past that deadline (what check_time_budget would throw on), for work
/// that can only be cancelled by a callback (Embree's BVH build) and must not throw there.
bool time_budget_exceeded();

}  // namespace vantage
