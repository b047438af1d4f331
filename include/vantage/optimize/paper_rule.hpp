#pragma once
/// The altitude rule of the paper's Algorithm 1 (Step II, lines 9–16), once: the art-gallery
/// planner (plan/) and the paper_rule baseline of `vantage optimize` both call it, each with the
/// symbols it knows (the planner from its triangulation and prisms, the baseline from the
/// waypoints' Delaunay triangulation and the obstacles found in the raster).
#include <vector>

#include "vantage/camera/cone.hpp"

namespace vantage::optimize {

/// An obstacle within reach of the waypoint (lines 13 and 15).
struct PaperRuleObstacle {
  double top_z_m = 0.0;  ///< b (line 13) or a (line 15): its top, local z (m)
  double d_e_m = 0.0;    ///< d_e: the farthest vertex of its top face from the waypoint, XY (m)
  bool under = false;    ///< the waypoint is over it (line 15) rather than beside it (line 13)
};

/// The symbols of lines 11–15 for one waypoint. Metres; z values are local z.
struct PaperRuleInputs {
  double d_l_m = 0.0;       ///< d_l: the longest triangulation side at the waypoint (XY)
  double ground_z_m = 0.0;  ///< the even ground the relief c is measured from
  double relief_c_m = 0.2;  ///< c: |z_g| ≤ c over the even ground (Table 4: 0.2 m; --relief-c)
  double zmin_z_m = 0.0;    ///< Zmin as local z
  double c2_m = 0.0;        ///< c2: clearance above an obstacle
  std::vector<PaperRuleObstacle> obstacles;
};

struct PaperRuleAltitude {
  double z_m = 0.0;      ///< local z, not yet capped at Zmax (line 9's loop bound)
  int line = 11;         ///< the line that decided: 11 (even area), 13 (beside an obstacle), 15 (above one)
  double d_hat_m = 0.0;  ///< d̂ = max(d_e, d_l) of the obstacle that decided (0 for line 11)
};

/// z = max{Zmin, ground + c + d_l / tan(α/2), b + c2 + d̂ / tan(α/2) for each obstacle}. The
/// paper applies one branch per waypoint; with one obstacle the max is that branch's value (the
/// even-ground term is below it whenever the obstacle is taller than c), with several it is the
/// height from which every one of them is seen. O(obstacles).
PaperRuleAltitude paper_rule_altitude(const PaperRuleInputs& in, const camera::ConeCamera& cone);

}  // namespace vantage::optimize
