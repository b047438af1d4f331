#pragma once
/// Fill-gaps for photogrammetry (issue 27 item 6, `plan fill-gaps --objective reconstructability`):
/// add cameras to a plan until the area share of the target whose reconstructability q
/// (coverage/reconstruction.hpp, Smith et al. 2018's pair heuristic) reaches the q target is at
/// least a share target. Candidates are the vantage-set lattice (plan/candidates.hpp), each posed
/// at nadir and, for every oblique pitch asked for, looking north, east, south and west; each
/// candidate's visible set is traced once with the real kernel, and the greedy picks, round by
/// round, the candidate that lifts the most area over the q target.
#include <cstddef>
#include <string>
#include <vector>

#include "vantage/camera/frustum.hpp"
#include "vantage/core/budget.hpp"
#include "vantage/coverage/reconstruction.hpp"
#include "vantage/coverage/visibility.hpp"
#include "vantage/geometry/polygon.hpp"
#include "vantage/plan/candidates.hpp"

namespace vantage::plan {

struct ReconFillParams {
  CandidateParams candidates;
  /// Candidate angles off nadir, degrees, each in [0, 90): 0 is one nadir pose; an oblique angle a
  /// gives four poses (gimbal pitch a − 90, headings 0, 90, 180, 270). Oblique angles need a
  /// frustum camera (the cone looks straight down).
  std::vector<double> pitch_candidates_deg{0.0};
  /// q threshold (share_at_target) and d_max; dmax_m must be set (validate()).
  coverage::ReconstructionOptions recon;
  /// Stop once this area share of the target has q ≥ recon.target.
  double target_share = 0.95;
  /// At most this many cameras added (0: no limit).
  std::size_t max_added = 0;
  /// Time budget: past it the greedy stops with what it added (status stopped_at_budget).
  Budget budget;
  /// Throws a usage error naming the option out of range (`pitch_candidates`, `target_share`…).
  void validate(bool frustum) const;
};

/// Why the greedy stopped.
enum class ReconFillStatus {
  kReached,              ///< target_share reached (or already met)
  kCandidatesExhausted,  ///< no candidate left raises any sample's q
  kMaxAdded,             ///< max_added cameras added
  kStoppedAtBudget,      ///< the time budget ran out
};
/// "reached", "candidates_exhausted", "max_added", "stopped_at_budget".
std::string recon_fill_status_name(ReconFillStatus s);

struct ReconFillResult {
  std::vector<camera::Pose> added;  ///< in the order the greedy chose them
  ReconFillStatus status = ReconFillStatus::kReached;
  /// Area share with q ≥ target before and after, as the greedy counts it: every pair of every
  /// view (no max_views bound) and the sigmoids evaluated directly; the caller's audit
  /// (ReconstructionAccumulator) gives the reported figures.
  double share_before = 0.0, share_after = 0.0;
  std::size_t candidates = 0;  ///< candidate poses traced
  std::size_t rounds = 0;      ///< candidate gains measured (evaluations)
};

/// Adds cameras to `plan` (posed as flown). `kernel`'s target is the target; its options give
/// the camera model (frustum or cone) and the visibility limits. Deterministic on any thread
/// count. Cost: one trace per candidate pose, then per round the gains of the candidates whose
/// samples changed, O(Σ their samples · views).
ReconFillResult plan_recon_fill(const coverage::VisibilityKernel& kernel, const scene::Scene& scene,
                                const geometry::MultiPolygon& area, const std::vector<camera::Pose>& plan,
                                const ReconFillParams& params);

}  // namespace vantage::plan
