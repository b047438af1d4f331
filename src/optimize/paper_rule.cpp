#include "vantage/optimize/paper_rule.hpp"

#include <algorithm>

namespace vantage::optimize {

PaperRuleAltitude paper_rule_altitude(const PaperRuleInputs& in, const camera::ConeCamera& cone) {
  PaperRuleAltitude out;
  out.z_m = std::max(in.zmin_z_m, in.ground_z_m + in.relief_c_m + cone.height_for_radius(in.d_l_m));
  for (const auto& o : in.obstacles) {
    const double d_hat = std::max(o.d_e_m, in.d_l_m);
    const double z = o.top_z_m + in.c2_m + cone.height_for_radius(d_hat);
    if (z > out.z_m) {
      out.z_m = z;
      out.line = o.under ? 15 : 13;
      out.d_hat_m = d_hat;
    }
  }
  return out;
}

}  // namespace vantage::optimize
