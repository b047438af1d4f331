#pragma once
/// Runs untrusted-input work (a third-party importer on a user's file) in a forked child process
/// under memory and time limits, so that a crash, a runaway allocation or an endless loop inside
/// the library becomes a one-line vantage::Error instead of taking the process down.
#include <functional>
#include <string>

#include "vantage/core/budget.hpp"

namespace vantage {

struct IsolationLimits {
  std::size_t memory_bytes = 0;  ///< address space the child may add to what it inherits; 0 = the memory budget left
  double seconds = 0.0;          ///< wall-clock limit; 0 = `budget`'s time left, at most kDefaultIsolatedSeconds
  /// What set memory_bytes, for the out-of-memory message ("the import limit for a 309 B file");
  /// empty = the message names --max-memory.
  std::string memory_rule = {};
  Budget budget = {};  ///< the caller's budget: bounds the child's time when `seconds` is 0, its memory when `memory_bytes` is
};
/// Time a single isolated import may take when the run has no --max-seconds: generous for a big
/// city model, short enough that a hang is noticed.
inline constexpr double kDefaultIsolatedSeconds = 600.0;

/// Calls `work` in a forked child and returns the bytes it returned. The child's exceptions come
/// back as vantage::Error: a vantage::Error keeps its category and message; std::bad_alloc (the
/// memory limit) becomes "<file>: reading it needs more than N of memory; --max-memory is …" (or
/// "…; N is <memory_rule>; raise it with --max-memory");
/// another exception "<file>: cannot read it: <what, cut to 80 printable characters>". A child killed
/// by a signal throws "<file>: <what> crashed on it (SIGSEGV): the file is malformed"; one over the time
/// limit is killed and throws "… did not finish within N s". `file` names the input in the messages,
/// `what` the library ("assimp"). Cost: one fork (copy-on-write, ~1 ms) plus the work and the copy
/// of its result through a pipe. Do not call while other threads hold locks the child needs.
std::string run_isolated(const std::function<std::string()>& work, const std::string& file, const std::string& what,
                         const IsolationLimits& limits = {});

/// `text` cut to at most `max_chars` bytes with "…" when cut, control bytes (newlines, escapes,
/// DEL) replaced by '?': for echoing input in one-line messages. UTF-8 bytes are kept.
std::string printable_excerpt(const std::string& text, std::size_t max_chars = 80);

}  // namespace vantage
