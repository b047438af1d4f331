#pragma once
/// `vantage optimize` as a library call: the input plan's constraints checked, the optimizer
/// run (with its retry policy), and the plan compared before/after and with both baselines —
/// so that a library caller gets exactly the result the CLI reports.
#include <optional>
#include <vector>

#include "vantage/coverage/visibility.hpp"
#include "vantage/optimize/altitude_constraints.hpp"
#include "vantage/optimize/altitude_optimizer.hpp"
#include "vantage/optimize/baselines.hpp"
#include "vantage/optimize/plan_evaluation.hpp"
#include "vantage/optimize/recon_refine.hpp"

namespace vantage::optimize {

struct AltitudeStudy {
  std::vector<double> z_before;             ///< the input altitudes (local z)
  std::vector<Violation> input_violations;  ///< constraints the input plan breaks
  OptimizeResult result;                    ///< the optimized altitudes; evaluations and seconds summed over runs
  int runs = 1;                             ///< optimizer runs (2 when the retry below ran)
  PlanEvaluation before, after;
  UniformBaseline uniform;
  PlanEvaluation uniform_eval;
  PaperRuleBaseline paper;
  PlanEvaluation paper_eval;
  /// --objective recon-p05: the refinement of the optimizer's plan (result.z and `after` are its
  /// plan, result.objective_value its p05).
  std::optional<ReconRefinement> recon;
};

/// Optimizes the altitudes z_before against `kernel` under `constraints` and evaluates the
/// input, the result and both baselines with the same kernel. The paper rule's altitudes seed
/// the optimizer. Policy: the uniform baseline is the lowest common height that reaches the
/// optimum's coverage, so it may overshoot it by one step of its coverage curve; the optimizer
/// then runs once more with it as a plan to reach and keeps that run when it covers at least as
/// much. With Objective::kReconP05 the optimizer and baselines run as for gsd-mean, then
/// refine_recon_p05 refines the optimizer's plan. Deterministic for the constraints' seed on any thread count. Throws what
/// optimize_altitudes throws.
AltitudeStudy study_altitudes(const coverage::VisibilityKernel& kernel, const AltitudeConstraints& constraints,
                              const std::vector<double>& z_before);

}  // namespace vantage::optimize
