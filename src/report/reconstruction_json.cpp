#include "reconstruction_json.hpp"

namespace vantage::report::detail {

nlohmann::ordered_json reconstruction_json(const coverage::Reconstruction& r, const std::string& dmax_source,
                                           const coverage::Reachability* reach) {
  using nlohmann::ordered_json;
  const auto& o = r.options;
  const auto& c = o.constants;
  ordered_json views = ordered_json::object();
  for (int k = 0; k < 6; ++k) views[k == 5 ? std::string("5+") : std::to_string(k)] = r.views_histogram[k];
  ordered_json weak = ordered_json::array();
  for (const auto& [i, j] : r.graph.weak_links) weak.push_back({i, j});
  ordered_json j = {{"heuristic",
                     "Smith et al. 2018: sum over view pairs of sigma(a; alpha0, k0) * min(1 - l/dmax) * "
                     "(1 - sigma(a; alpha1, k1)) * min(cos theta)"},
                    {"dmax_m", o.dmax_m},
                    {"dmax_source", dmax_source},
                    {"constants", {{"alpha0_rad", c.alpha0_rad}, {"k0", c.k0}, {"alpha1_rad", c.alpha1_rad}, {"k1", c.k1}}},
                    {"max_views", o.max_views},
                    {"samples_over_bound", r.samples_over_bound},
                    {"target", o.target},
                    {"mean", r.mean},
                    {"p05", r.p05},
                    {"share_at_target", r.share_at_target},
                    {"views_histogram", views},
                    {"parallax_p50_deg", r.parallax_p50_deg},
                    {"tri_error", "per sample: min over view pairs of max(GSD_i, GSD_j) / sin(parallax), cm"},
                    {"link",
                     {{"min_parallax_deg", o.link_min_parallax_deg},
                      {"max_parallax_deg", o.link_max_parallax_deg},
                      {"max_gsd_ratio", o.link_max_gsd_ratio},
                      {"min_overlap", o.link_min_overlap},
                      {"min_area_m2", o.link_min_area_m2}}},
                    {"links", r.links},
                    {"blocks", r.graph.blocks.size()},
                    {"block_cameras", r.graph.blocks},
                    {"unlinked_cameras", r.graph.unlinked},
                    {"blind_cameras", r.blind_cameras},
                    {"weak_links", weak}};
  if (!reach) return j;
  const auto& q = reach->options;
  j["unseen_area_m2"] = reach->unseen_area_m2;
  j["unreachable_area_m2"] = reach->unreachable_area_m2;
  j["missed_area_m2"] = reach->missed_area_m2;
  j["reachability"] = {{"method",
                        "per unseen sample: rays directions in the cone of max_incidence_deg around its normal (a Fibonacci "
                        "spiral turned by a hash of the sample and the seed); one counts when it reaches dmax_m unblocked "
                        "and its end is zmin_m or more above the surface below it; unreachable = none counts"},
                       {"rays", q.rays},
                       {"seed", q.seed},
                       {"dmax_m", q.dmax_m},
                       {"zmin_m", q.zmin_m},
                       {"max_incidence_deg", q.max_incidence_deg},
                       {"unseen_samples", reach->unseen_samples},
                       {"unreachable_samples", reach->unreachable_samples},
                       {"rays_traced", reach->rays_traced}};
  return j;
}

}  // namespace vantage::report::detail
