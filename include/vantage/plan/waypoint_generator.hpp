#pragma once
/// Waypoint generators behind one small interface, looked up by name (STYLE.md, "Swappable
/// algorithms"): "lattice" (Section 2.2.1), "art-gallery" (Algorithm 1) and "greedy"
/// (occlusion-aware vantage sets). Each is called once per problem; the caller audits the
/// result with the same kernel, so that all are compared by the same metric.
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "vantage/coverage/visibility.hpp"
#include "vantage/geometry/extrude.hpp"
#include "vantage/plan/art_gallery.hpp"
#include "vantage/plan/lattice.hpp"
#include "vantage/plan/vantage_sets.hpp"

namespace vantage::plan {

/// One planning problem. Everything is borrowed and must outlive the call.
struct PlanningProblem {
  const scene::Scene* scene = nullptr;
  const coverage::VisibilityKernel* kernel = nullptr;  ///< over the problem's target and camera
  const geometry::MultiPolygon* area = nullptr;
  const std::vector<geometry::Prism>* obstacles = nullptr;  ///< may be empty (not null)
};

enum class GenerationStatus {
  kComplete,           ///< the method's goal is met (its own coverage guarantee or target)
  kTargetUnreachable,  ///< greedy: no candidate set reaches the target coverage
  kBudget,             ///< stopped by a budget
};

std::string generation_status_name(GenerationStatus status);

struct GeneratedWaypoints {
  std::vector<Vec3> positions;  ///< input coordinates
  GenerationStatus status = GenerationStatus::kComplete;
  std::string status_message;   ///< why, when not complete
  std::optional<double> bound;  ///< Kershner lower bound (lattice), Algorithm 1's upper bound
  std::string bound_kind;       ///< "kershner_lower", "algorithm1_upper" or empty
  /// Method-specific numbers and strings for the report (waypoints.json "details").
  std::vector<std::pair<std::string, double>> numbers;
  std::vector<std::pair<std::string, std::string>> texts;
  std::vector<std::pair<std::string, std::vector<double>>> lists;
  std::vector<std::string> warnings;
};

class WaypointGenerator {
 public:
  virtual ~WaypointGenerator() = default;
  virtual std::string_view name() const = 0;
  /// Throws vantage::Error for input the method cannot take (kUsage / kInput).
  virtual GeneratedWaypoints generate(const PlanningProblem& problem) const = 0;
};

/// Parameters of every method; each generator reads its own.
struct GeneratorParams {
  LatticeParams lattice;
  ArtGalleryParams art_gallery;
  VantageSetParams greedy;
};

/// The generator called `name`, or nullptr when there is none.
std::unique_ptr<WaypointGenerator> make_waypoint_generator(std::string_view name, const GeneratorParams& params);
/// Names make_waypoint_generator knows, in a fixed order.
std::vector<std::string> waypoint_generator_names();

}  // namespace vantage::plan
