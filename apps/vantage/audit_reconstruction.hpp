#pragma once
// `vantage audit --reconstructability`: its options, and the run after the trace (untiled over
// the audit's target, or tiled band by band), the files' inputs and the printed lines.
#include <CLI/CLI.hpp>

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "vantage/coverage/audit.hpp"
#include "vantage/coverage/reachability.hpp"
#include "vantage/coverage/reconstruction.hpp"
#include "vantage/report/audit_files.hpp"
#include "vantage/site/site.hpp"

namespace vantage::cli {

struct ReconOptions {
  bool on = false;               ///< --reconstructability
  std::optional<double> dmax_m;  ///< --recon-dmax (default: default_reconstruction_dmax)
  std::optional<double> target;  ///< --recon-target (default ReconstructionOptions::target)
  // The reachability of the unseen samples (always with --reconstructability).
  std::optional<int> reach_rays;              ///< --reach-rays (default ReachabilityOptions::rays)
  std::optional<double> reach_zmin_m;         ///< --reach-zmin (default ReachabilityOptions::zmin_m)
  std::optional<double> reach_incidence_deg;  ///< --reach-incidence (default 75, at most the camera's limit)
  std::uint64_t seed = 1;                     ///< --seed: turns the directions per sample
  /// Throws a usage error for --recon-* or --reach-* without --reconstructability or out of range.
  void validate() const;
};

void add_recon_options(CLI::App* sub, ReconOptions& o);

class AuditReconstruction {
 public:
  explicit AuditReconstruction(const ReconOptions& o) : o_(o) {}
  bool on() const { return o_.on; }
  /// Scores the untiled audit's target from the audit's cameras (traced once more as visible sets).
  void run(const site::Site& site, const coverage::Audit& audit, const coverage::Target& target,
           const coverage::VisibilityOptions& vis);
  /// The same for a tiled audit, band by band over the raster of `sampling` (no per-sample values).
  void run_tiled(const site::Site& site, const coverage::Audit& audit, const coverage::SamplingOptions& sampling,
                 const coverage::VisibilityOptions& vis);
  /// Sets the files' reconstruction inputs (nothing when off).
  void attach(report::AuditFiles& files) const;
  void print(bool quiet) const;

 private:
  coverage::ReconstructionOptions options(const site::Site& site, const coverage::Audit& audit,
                                          const coverage::VisibilityOptions& vis);
  ReconOptions o_;
  std::string dmax_source_;
  std::optional<coverage::Reconstruction> result_;
  std::optional<coverage::SampleReconstruction> samples_;
  coverage::ReachabilityOptions reach_options(const coverage::ReconstructionOptions& r,
                                              const coverage::VisibilityOptions& vis) const;
  std::optional<coverage::Reachability> reach_;
  std::vector<coverage::Reach> reach_samples_;  // untiled only
};

}  // namespace vantage::cli
