#pragma once
/// Travel time E(Γ) of a Bézier chain and its speed profile under a
/// multirotor's limits (the paper's Sec. 3.2.2, after its ref. [40]): a
/// forward–backward pass over a fine arc-length sampling of the chain. The
/// horizontal and the vertical motion are limited separately, as the paper's
/// controller treats them:
///   - speed: |v_h| ≤ v_hor and |v_z| ≤ v_ver, i.e. v ≤ min(v_hor / |T_h|,
///   v_ver / |T_z|) for
///     the unit tangent T = (T_h, T_z);
///   - acceleration a = s̈·T + v²·dT/ds (tangential + radial): its horizontal
///   part has norm
///     ≤ a_hor and its vertical part ≤ a_ver. The radial part caps the speed
///     (v²·|dT/ds|_h ≤ a_hor, v²·|dT/ds|_z ≤ a_ver; on a level curve v²κ ≤
///     a_hor) and leaves the tangential acceleration the rest: on a level curve
///     |s̈| ≤ √(a_hor² − a_rad²), the paper's a_tan; on a straight climb
///     |s̈|·|T_h| ≤ a_hor and |s̈|·|T_z| ≤ a_ver.
/// The lateral horizontal acceleration v²·|dT/ds|_h,⊥ equals v_h²·κ_h (κ_h:
/// curvature of the ground track), so v_h²·κ_h ≤ a_hor holds at every sample.
#include <cstddef>
#include <vector>

#include "vantage/core/types.hpp"
#include "vantage/plan/trajectory/bezier.hpp"

namespace vantage::plan::trajectory {

/// The vehicle's limits. Defaults: a real multirotor (10 m/s, 3 m/s, 3 m/s², 2
/// m/s²).
struct VehicleLimits {
  double v_hor = 10.0;  ///< maximal horizontal speed, m/s
  double v_ver = 3.0;   ///< maximal vertical speed, m/s
  double a_hor = 3.0;   ///< maximal horizontal acceleration, m/s²
  double a_ver = 2.0;   ///< maximal vertical acceleration, m/s²
  /// The paper's Table 4: a_ver 0.5 m/s², a_hor 1.2 m/s², v_ver 0.5 m/s,
  /// v_hor 1.2 m/s.
  static VehicleLimits paper();
  /// Throws vantage::Error (usage) naming --v-hor, --v-ver, --a-hor or --a-ver
  /// when a value is not positive and finite.
  void validate() const;
};

/// One sample of a speed profile (a point of the fine arc-length sampling).
struct ProfileSample {
  double s = 0.0;               ///< arc length from the start, metres
  double t = 0.0;               ///< time from the start, seconds
  Vec3 p = Vec3::Zero();        ///< position, metres
  Vec3 v = Vec3::Zero();        ///< velocity vector, m/s (speed · unit tangent)
  double speed = 0.0;           ///< |v|, m/s
  double curvature = 0.0;       ///< 3D curvature κ, 1/m (of the curve the sample
                                ///< starts; +∞ at a cusp)
  double curvature_h = 0.0;     ///< curvature κ_h of the ground track (XY projection), 1/m
  double tangential_acc = 0.0;  ///< s̈ on the piece of profile right after the sample, m/s²
  std::size_t curve = 0;        ///< the curve the sample lies on (the outgoing one at a joint)
  double param = 0.0;           ///< Bézier parameter t of the sample on `curve`
};

/// A speed profile along a chain: samples from the start (s = 0, t = 0) to the
/// end (s = length_m, t = time_s; for a closed chain the last sample is p₁
/// again).
struct SpeedProfile {
  std::vector<ProfileSample> samples;
  double time_s = 0.0;               ///< E(Γ), seconds
  double length_m = 0.0;             ///< arc length of the sampled chain, metres
  std::vector<double> curve_time_s;  ///< time spent on each curve, seconds (sums to time_s)
  /// Largest sample speed, m/s; 0 for no samples. O(samples).
  double max_speed() const;
};

/// The time-optimal speed profile of `chain` under `limits`: curve k is cut
/// into max(4, ⌈length_k / ds_m⌉) pieces of equal Bézier parameter; piece
/// lengths are exact to quadrature precision (3-point Gauss–Legendre per piece,
/// exact on straight pieces). The profile starts and ends at rest unless
/// `periodic` (persistent surveillance around a closed chain: the speed at p₁
/// is the same at the start and the end, the passes are iterated around the
/// loop until it converges). Each piece is flown with constant-acceleration
/// phases, so its time is exact (a straight rest-to-rest leg gives the analytic
/// trapezoid/triangle time); limits are met exactly at the samples, and with
/// `certify` (the default) also between consecutive samples: the velocity
/// vectors and the positions differenced over the piece's time stay within
/// a_hor, a_ver, v_hor and v_ver (up to 1e-9) (pieces beyond get lower speeds at both
/// ends and the passes are run again, up to 40 rounds) — what trajectory.csv
/// promises; without, the limits hold at the samples and to O(ds) between them,
/// and the time is that of travel_time. Throws vantage::Error (usage) on bad limits, ds_m ≤ 0, or
/// `periodic` on an open chain. A curve of zero length (two joints at one
/// place) takes no time; the vehicle stops there (its direction is undefined).
/// Cost: O(length / ds), ~0.2 µs per sample (measured: 2.2 ms for 100
/// curves, 4.8 km, ds 0.5 m).
SpeedProfile speed_profile(const BezierChain& chain, const VehicleLimits& limits, bool periodic, double ds_m = 0.25,
                           bool certify = true);

/// E(Γ): speed_profile(…, certify = false).time_s without storing the samples
/// (a lower bound of the certified profile's time, within a few per cent). Allocation-free
/// after the first call on a thread (per-thread scratch); thread-safe. Same
/// errors and cost as speed_profile.
double travel_time(const BezierChain& chain, const VehicleLimits& limits, bool periodic, double ds_m = 0.5);

/// Time on the consecutive curves first, first+1, …, first+count−1 (modulo
/// curves() when closed) alone, entering at a speed of at most v_start_max and
/// leaving at most v_end_max (m/s; 0 = at rest). What LIO evaluates when it
/// moves one joint: only the curves it touches change. Same cost per sample and
/// errors as travel_time (no `periodic` check: the ends are given).
double window_time(const BezierChain& chain, const VehicleLimits& limits, std::size_t first, std::size_t count,
                   double v_start_max, double v_end_max, double ds_m = 0.5);

/// The speed at every joint of the time-optimal profile (joint j at index j;
/// for an open chain the ends are 0, for a closed rest-to-rest profile joint 0
/// is 0), and E(Γ) in *time_s when given. Same cost as travel_time.
std::vector<double> joint_speeds(const BezierChain& chain, const VehicleLimits& limits, bool periodic, double ds_m = 0.5,
                                 double* time_s = nullptr);

}  // namespace vantage::plan::trajectory
