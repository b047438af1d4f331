#include "sight_json.hpp"

#include <cmath>

namespace vantage::report::detail {

using nlohmann::ordered_json;

namespace {

ordered_json stretches_json(const std::vector<coverage::Stretch>& s) {
  ordered_json a = ordered_json::array();
  for (const auto& [from, to] : s) a.push_back({from, to});
  return a;
}

ordered_json observer_json(const coverage::Observer& o) {
  return {{"label", o.label},    {"x", o.position.x()},    {"y", o.position.y()},
          {"z", o.position.z()}, {"height_m", o.height_m}, {"source", o.source}};
}

ordered_json xyz(const Vec3& p) { return ordered_json::array({p.x(), p.y(), p.z()}); }

}  // namespace

void add_leg_sight(ordered_json& leg, const coverage::LegSight& s, bool pilots, bool radios) {
  if (pilots) {
    leg["los_share"] = s.los_share;
    leg["los_lost_m"] = s.los_lost_m;
    leg["los_lost"] = stretches_json(s.lost);
    leg["los_certified_share"] = s.los_certified_share;
    leg["max_distance_m"] = s.max_distance_m;
    leg["beyond_vlos_m"] = s.beyond_vlos_m;
  }
  if (radios) leg["fresnel_share"] = s.fresnel_share;
}

ordered_json line_of_sight_json(const coverage::LineOfSight& los) {
  ordered_json j;
  ordered_json pilots = ordered_json::array(), radios = ordered_json::array();
  for (const auto& o : los.pilots) pilots.push_back(observer_json(o));
  for (const auto& o : los.radios) radios.push_back(observer_json(o));
  j["observers"] = pilots;
  j["step_m"] = los.settings.step_m;
  j["length_m"] = los.length_m;
  j["legs_with_loss"] = los.legs_with_loss;
  j["lost_length_m"] = los.lost_length_m;
  j["los_share"] = los.length_m > 0 ? 1.0 - los.lost_length_m / los.length_m : 1.0;
  j["certified_share"] = los.certified_share;
  j["max_distance_m"] = los.max_distance_m;
  j["vlos_max_distance_m"] = los.settings.vlos_max_distance_m;
  j["vlos_max_distance_source"] = los.settings.vlos_source;
  j["beyond_vlos_m"] = los.beyond_vlos_m;
  j["legs_beyond_vlos"] = los.legs_beyond_vlos;
  // Where the distance is exceeded: leg, metres along it, and the points.
  ordered_json where = ordered_json::array();
  for (const auto& leg : los.legs)
    for (const auto& [a, b] : leg.beyond_vlos) where.push_back({{"from", leg.from}, {"to", leg.to}, {"along_m", {a, b}}});
  j["beyond_vlos"] = where;
  j["radio"] = {{"antennas", radios},
                {"antenna_source", los.settings.radio_source},
                {"frequency_ghz", los.settings.radio_frequency_ghz},
                {"wavelength_m", coverage::wavelength_m(los.settings.radio_frequency_ghz)},
                {"fresnel_clear_share_required", los.settings.fresnel_clear_share},
                {"fresnel_share", los.fresnel_share}};
  j["rays"] = los.rays;
  j["distance_queries"] = los.distance_queries;
  j["seconds"] = los.seconds;
  return j;
}

ordered_json rth_json(const coverage::ReturnToHome& r) {
  ordered_json j;
  j["behaviour"] = coverage::rth_behaviour_name(r.settings.behaviour);
  j["altitude_m"] = r.settings.altitude_m;
  j["home"] = {{"x", r.home.x()}, {"y", r.home.y()}, {"z", r.home.z()}, {"source", r.home_source}};
  j["clearance_m"] = r.settings.clearance_m;
  j["step_m"] = r.settings.step_m;
  j["cell_m"] = r.cell_m;
  j["samples"] = r.samples;
  j["unsafe_samples"] = r.unsafe_samples;
  j["unsafe_share"] = r.unsafe_share;
  j["safe"] = r.unsafe_samples == 0;
  j["worst"] = {{"at", xyz(r.worst.at)},
                {"leg", r.worst.leg},
                {"return_z", r.worst.return_z},
                {"required_z", r.worst.required_z},
                {"climb_blocked", r.worst.climb_blocked},
                {"unsafe", r.worst.unsafe},
                {"safe_rth_altitude_m", r.worst.safe_rth_altitude_m}};
  j["safe_rth_altitude_m"] = r.worst.safe_rth_altitude_m;
  j["min_safe_rth_altitude_m"] = r.min_safe_rth_altitude_m;
  ordered_json unsafe = ordered_json::array();
  for (const auto& s : r.unsafe)
    unsafe.push_back(
        {{"at", xyz(s.at)}, {"leg", s.leg}, {"safe_rth_altitude_m", s.safe_rth_altitude_m}, {"climb_blocked", s.climb_blocked}});
  j["unsafe"] = unsafe;
  j["unsafe_listed_max"] = coverage::ReturnToHome::kMaxListed;
  j["seconds"] = r.seconds;
  j["raster_seconds"] = r.raster_seconds;
  return j;
}

void put_path_sight(ordered_json& j, const coverage::LineOfSight* los, const coverage::ReturnToHome* rth) {
  if (los) {
    j["line_of_sight"] = line_of_sight_json(*los);
    ordered_json legs = ordered_json::array();
    for (std::size_t k = 0; k < los->legs.size(); ++k) {
      const auto& l = los->legs[k];
      ordered_json leg = {{"leg", k}, {"from", l.from}, {"to", l.to}, {"length_m", l.length_m}};
      add_leg_sight(leg, l, !los->pilots.empty(), !los->radios.empty());
      legs.push_back(std::move(leg));
    }
    j["sight_legs"] = legs;
  }
  if (rth) j["rth"] = rth_json(*rth);
}

}  // namespace vantage::report::detail
