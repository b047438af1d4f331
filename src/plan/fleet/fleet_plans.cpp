#include "vantage/plan/fleet/fleet_plans.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <map>
#include <optional>

#include "vantage/plan/tour/cluster_fleet.hpp"

namespace vantage::plan::fleet {

namespace {

std::vector<tour::PlannedTour> cluster_fleet_tours(const std::vector<Vec2>& xy, int uavs, const tour::TourParams& p) {
  std::vector<tour::PlannedTour> out;
  for (auto& a : tour::plan_cluster_fleet(xy, uavs, p).aircraft) out.push_back(std::move(a.planned));
  return out;
}

double longest_m(const std::vector<tour::PlannedTour>& tours) {
  double m = 0.0;
  for (const auto& t : tours) m = std::max(m, t.tour.length_m());
  return m;
}

// `fleet` with its longest loop's share flown by two aircraft (the cluster fleet of that share,
// its labels kept); nullopt when that share is a single waypoint.
std::optional<std::vector<tour::PlannedTour>> split_longest(const std::vector<Vec2>& xy, const tour::TourParams& p,
                                                            const std::vector<tour::PlannedTour>& fleet) {
  std::size_t worst = 0;
  for (std::size_t k = 1; k < fleet.size(); ++k)
    if (fleet[k].tour.length_m() > fleet[worst].tour.length_m()) worst = k;
  std::vector<std::size_t> share = fleet[worst].tour.order;
  if (share.size() < 2) return std::nullopt;
  std::sort(share.begin(), share.end());
  std::vector<Vec2> sub;
  tour::TourParams sp = p;
  sp.cluster_of.clear();
  for (std::size_t i : share) {
    sub.push_back(xy[i]);
    if (!p.cluster_of.empty()) sp.cluster_of.push_back(p.cluster_of[i]);
  }
  std::vector<tour::PlannedTour> out;
  for (std::size_t k = 0; k < fleet.size(); ++k)
    if (k != worst) out.push_back(fleet[k]);
  for (tour::PlannedTour& t : cluster_fleet_tours(sub, 2, sp)) {
    for (std::size_t& i : t.tour.order) i = share[i];
    out.push_back(std::move(t));
  }
  return out;
}

}  // namespace

std::vector<tour::PlannedTour> plan_fleet_tours(const std::vector<Vec2>& xy, const tour::TourParams& p, int uavs,
                                                FleetMode mode) {
  if (uavs == 1) return {tour::plan_tour(xy, p)};
  if (mode == FleetMode::kSpaced) return std::vector<tour::PlannedTour>(std::size_t(uavs), tour::plan_tour(xy, p));
  // Grown one aircraft at a time from the two-aircraft cluster fleet: for each K the K−1 fleet
  // with its longest loop's share split between two aircraft, and a fresh cluster fleet of K,
  // the one with the shorter longest loop kept (the fresh one on a tie). So K aircraft are never
  // slower than the K−1 kept before unless both candidates are (issue 35).
  std::vector<tour::PlannedTour> fleet = cluster_fleet_tours(xy, 2, p);
  for (int k = 3; k <= uavs; ++k) {
    std::vector<tour::PlannedTour> fresh = cluster_fleet_tours(xy, k, p);
    std::optional<std::vector<tour::PlannedTour>> grown = split_longest(xy, p, fleet);
    fleet = grown && longest_m(*grown) < longest_m(fresh) ? std::move(*grown) : std::move(fresh);
  }
  return fleet;
}

std::vector<coverage::TimedRoute> tour_fleet_routes(const std::vector<tour::PlannedTour>& tours, const std::vector<double>& z,
                                                    double step_m, double speed_mps, FleetMode mode) {
  std::vector<coverage::TimedRoute> routes;
  for (const auto& a : tours) {
    routes.push_back(tour_route(tour::densify(a.tour, z, step_m), a.tour.length_m(), speed_mps));
    // Aircraft spaced on one loop fly copies of the first.
    if (mode == FleetMode::kSpaced) return spaced_routes(routes[0], int(tours.size()));
  }
  return routes;
}

FleetTrajectories plan_fleet_trajectories(const site::Site& site, const std::vector<Vec3>& waypoints,
                                          const trajectory::TrajectoryParams& p, int uavs, FleetMode mode,
                                          const trajectory::Trajectory* single, std::vector<std::string>* notes) {
  FleetTrajectories f;
  auto input_order = [&](const trajectory::Trajectory& t, const std::vector<std::size_t>& subset) {
    std::vector<std::size_t> order;
    if (p.method == "tos") return order;  // tos flies its own lattice, not the input waypoints
    for (std::size_t i : t.order) order.push_back(subset.empty() ? i : subset[i]);
    return order;
  };
  if (uavs == 1 || mode == FleetMode::kSpaced) {
    const trajectory::Trajectory t = single ? *single : trajectory::plan_trajectory(site, waypoints, p);
    f.aircraft.assign(std::size_t(uavs), t);
    f.orders.assign(std::size_t(uavs), input_order(t, {}));
    return f;
  }
  // A multirotor loop needs two waypoints: plan_trajectory's own minimum.
  constexpr std::size_t kMinShare = 2;
  std::map<std::vector<std::size_t>, trajectory::Trajectory> planned;  // share → its loop
  auto plan_sets = [&](const std::vector<std::vector<std::size_t>>& sets) {
    FleetTrajectories out;
    for (const auto& subset : sets) {
      auto it = planned.find(subset);
      if (it == planned.end()) {
        std::vector<Vec3> pts;
        for (std::size_t i : subset) pts.push_back(waypoints[i]);
        it = planned.emplace(subset, trajectory::plan_trajectory(site, pts, p)).first;
      }
      out.aircraft.push_back(it->second);
      out.orders.push_back(input_order(it->second, subset));
    }
    return out;
  };
  std::vector<std::vector<std::size_t>> sets(1);
  for (std::size_t i = 0; i < waypoints.size(); ++i) sets[0].push_back(i);
  if (single) planned.emplace(sets[0], *single);
  f = plan_sets(sets);
  for (int k = 2; k <= uavs; ++k) {
    const double before = makespan_s(f);
    std::vector<std::vector<std::size_t>> grown = sets;
    const bool split = split_slowest(waypoints, grown, p.limits, p.seed, kMinShare, p.budget);
    const auto fresh = partition_waypoints(waypoints, k, p.limits, p.seed, kMinShare, p.budget);
    FleetTrajectories a = split ? plan_sets(grown) : FleetTrajectories{};
    FleetTrajectories b = plan_sets(fresh);
    const bool take_split = split && makespan_s(a) <= makespan_s(b);
    f = take_split ? std::move(a) : std::move(b);
    sets = take_split ? grown : fresh;
    if (notes && makespan_s(f) > before)
      notes->push_back(fmt::format(
          "--uavs {}: the best partition found takes {:.1f} s, longer than the {:.1f} s of {} aircraft ({}); "
          "{} aircraft finish sooner",
          k, makespan_s(f), before, k - 1,
          split ? "cutting the slowest loop in two and a fresh partition were both slower"
                : "no loop holds the 4 waypoints needed to cut it in two, each aircraft flying at least 2, and a fresh "
                  "partition was slower",
          k - 1));
  }
  return f;
}

double makespan_s(const FleetTrajectories& fleet) {
  double m = 0.0;
  for (const auto& t : fleet.aircraft) m = std::max(m, t.profile.time_s);
  return m;
}

std::vector<coverage::TimedRoute> trajectory_fleet_routes(const std::vector<trajectory::Trajectory>& aircraft, double step_m,
                                                          FleetMode mode) {
  std::vector<coverage::TimedRoute> routes;
  for (const auto& t : aircraft) {
    routes.push_back(profile_route(t.profile, step_m));
    if (mode == FleetMode::kSpaced) return spaced_routes(routes[0], int(aircraft.size()));
  }
  return routes;
}

}  // namespace vantage::plan::fleet
