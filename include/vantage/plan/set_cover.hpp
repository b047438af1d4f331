#pragma once
/// Weighted greedy set cover with lazy gain evaluation (Minoux's accelerated greedy), over sets
/// stored compactly as runs of consecutive element ids. On a raster target in raster order a
/// camera's visible set is a few runs per raster row, so runs take far less memory than ids.
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "vantage/core/budget.hpp"
#include "vantage/core/types.hpp"

namespace vantage::plan {

/// Element ids [begin, end).
struct IdRun {
  std::uint32_t begin = 0, end = 0;
};

/// Sets of element ids as runs, CSR: the runs of set s are runs[offsets[s] .. offsets[s + 1]),
/// ascending and disjoint.
class RunSets {
 public:
  /// Appends a set given as ascending ids (duplicates not allowed).
  void add_set(const std::uint32_t* ids, std::size_t n);
  /// Appends a set given as ascending, disjoint, non-empty runs.
  void add_runs(const std::vector<IdRun>& runs);

  std::size_t sets() const { return offsets_.size() - 1; }
  std::size_t runs() const { return runs_.size(); }
  std::uint64_t elements() const { return elements_; }  ///< sum of set sizes
  const IdRun* begin(std::size_t s) const { return runs_.data() + offsets_[s]; }
  const IdRun* end(std::size_t s) const { return runs_.data() + offsets_[s + 1]; }
  /// Memory held (bytes).
  std::size_t bytes() const { return offsets_.capacity() * sizeof(std::uint64_t) + runs_.capacity() * sizeof(IdRun); }

 private:
  std::vector<std::uint64_t> offsets_{0};
  std::vector<IdRun> runs_;
  std::uint64_t elements_ = 0;
};

struct SetCoverParams {
  /// Stop when the covered weight reaches this fraction of the total weight, in (0, 1].
  double target_fraction = 0.99;
  /// Stop after this many sets (a budget); the result then has status kBudget.
  std::size_t max_sets = std::numeric_limits<std::size_t>::max();
  /// C1: chosen sets' positions keep at least this distance (m); 0 = off. Needs positions.
  double min_separation_m = 0.0;
  /// Stops at it with the sets chosen so far (status kBudget; one clock read per chosen set).
  Budget budget;
  /// Throws vantage::Error (kUsage) naming the CLI option that is out of range.
  void validate() const;
};

enum class SetCoverStatus {
  kReached,      ///< target fraction reached
  kUnreachable,  ///< no remaining set adds weight: the union of all sets falls short
  kBudget,       ///< max_sets reached first
};

std::string set_cover_status_name(SetCoverStatus status);

struct SetCoverResult {
  std::vector<std::uint32_t> chosen;  ///< set indices in the order chosen
  std::vector<double> gains;          ///< weight each chosen set added
  SetCoverStatus status = SetCoverStatus::kReached;
  double covered_weight = 0.0;  ///< including the initially covered elements
  double total_weight = 0.0;
  double coverage() const { return total_weight > 0.0 ? covered_weight / total_weight : 0.0; }
  /// Fraction covered by all sets together (plus the initial cover): the most any choice reaches.
  double reachable_fraction = 0.0;
  double initial_fraction = 0.0;       ///< fraction covered before any set was chosen
  std::uint64_t gain_evaluations = 0;  ///< set gains computed (lazy evaluation keeps this low)
  std::uint64_t elements_scanned = 0;  ///< element visits in those evaluations
};

/// Greedy: repeatedly take the set adding the most uncovered weight (ties: the lowest index),
/// evaluating gains lazily from a priority queue of upper bounds; exactly the plain greedy's
/// choice. `weights` per element (> 0); `initially_covered` (empty or one flag per element)
/// marks elements already covered (fill-gaps). `positions` (one per set) only with
/// min_separation_m > 0. O(Σ|S| + evaluations · |S|) time, O(elements + sets) extra memory.
SetCoverResult greedy_set_cover(const RunSets& sets, const std::vector<float>& weights, const SetCoverParams& params,
                                const std::vector<std::uint8_t>& initially_covered = {}, const std::vector<Vec3>& positions = {});

}  // namespace vantage::plan
