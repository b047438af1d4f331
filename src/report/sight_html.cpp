#include "sight_html.hpp"

#include <fmt/format.h>

#include <sstream>

namespace vantage::report::detail {

namespace {

std::string rth_text(const json& r) {
  const double share = jnum(r, "unsafe_share");
  if (share > 0)
    return fmt::format("RTH at {} m unsafe from {} of the route (safe at {} m)", fixed(jnum(r, "altitude_m"), 0), percent(share),
                       fixed(jnum(r, "min_safe_rth_altitude_m"), 1));
  return fmt::format("RTH at {} m safe from the whole route", fixed(jnum(r, "altitude_m"), 0));
}

}  // namespace

void sight_verdict(const json& j, std::size_t legs, std::vector<std::string>& parts, bool& ok) {
  if (j.contains("line_of_sight") && j["line_of_sight"].is_object()) {
    const json& l = j["line_of_sight"];
    if (l.contains("observers") && l["observers"].is_array() && !l["observers"].empty()) {
      const double lost = jnum(l, "legs_with_loss"), beyond = jnum(l, "legs_beyond_vlos");
      ok = ok && !(lost > 0) && !(beyond > 0);
      parts.push_back(lost > 0 ? fmt::format("line of sight lost on {} of {} legs ({} m)", fixed(lost, 0), legs,
                                             fixed(jnum(l, "lost_length_m"), 1))
                               : "in the pilot's line of sight throughout");
      if (beyond > 0)
        parts.push_back(fmt::format("{} legs beyond {} m", fixed(beyond, 0), fixed(jnum(l, "vlos_max_distance_m"), 0)));
    }
    if (l.contains("radio")) parts.push_back(fmt::format("Fresnel zone clear on {}", percent(jnum(l["radio"], "fresnel_share"))));
  }
  if (j.contains("rth") && j["rth"].is_object()) {
    ok = ok && !(jnum(j["rth"], "unsafe_share") > 0);
    parts.push_back(rth_text(j["rth"]));
  }
}

void sight_tiles(const json& j, std::vector<Tile>& t) {
  if (j.contains("line_of_sight") && j["line_of_sight"].is_object()) {
    const json& l = j["line_of_sight"];
    const double share = jnum(l, "los_share");
    t.push_back(
        {"line of sight", percent(share), "line_of_sight.los_share", share, share < 1.0 ? -1 : 1,
         fmt::format("lost {} m; farthest {} m", fixed(jnum(l, "lost_length_m"), 0), fixed(jnum(l, "max_distance_m"), 0))});
  }
  if (j.contains("rth") && j["rth"].is_object()) {
    const json& r = j["rth"];
    const double safe = jnum(r, "min_safe_rth_altitude_m");
    t.push_back({"safe RTH altitude", safe > 0 ? fixed(safe, 1) + " m" : std::string("any (own altitude)"),
                 "rth.min_safe_rth_altitude_m", safe, jnum(r, "unsafe_share") > 0 ? -1 : 1,
                 "set " + fixed(jnum(r, "altitude_m"), 0) + " m"});
  }
}

std::string sight_html(const json& j, const char* legs_key) {
  std::ostringstream o;
  const json legs = j.value(legs_key, json::array());
  if (j.contains("line_of_sight") && j["line_of_sight"].is_object()) {
    const json& l = j["line_of_sight"];
    std::string who;
    for (const auto& ob : l.value("observers", json::array()))
      who += fmt::format("{}{} at ({}, {}, {})", who.empty() ? "" : ", ", jstr(ob, "label"), fixed(jnum(ob, "x"), 1),
                         fixed(jnum(ob, "y"), 1), fixed(jnum(ob, "z"), 1));
    const json radio = l.value("radio", json::object());
    o << "<h4>Line of sight along the legs</h4><p>"
      << (who.empty() ? std::string("No pilot given (radio only).") : "Observers: " + who + ".")
      << fmt::format(" Checked every {} m; VLOS range {} m ({}). Radio: {} GHz from {}, first Fresnel zone {} clear required.",
                     fixed(jnum(l, "step_m"), 2), fixed(jnum(l, "vlos_max_distance_m"), 0), jstr(l, "vlos_max_distance_source"),
                     fixed(jnum(radio, "frequency_ghz"), 2), jstr(radio, "antenna_source"),
                     percent(jnum(radio, "fresnel_clear_share_required")))
      << "</p>";
    std::vector<std::vector<Cell>> rows;
    for (const auto& leg : legs) {
      if (!leg.contains("los_share") && !leg.contains("fresnel_share")) continue;
      rows.push_back({Cell::number(jnum(leg, "from") + 1, 0), Cell::number(jnum(leg, "to") + 1, 0),
                      Cell::number(jnum(leg, "length_m"), 1, "m"), Cell::number(100.0 * jnum(leg, "los_share"), 1, "%"),
                      Cell::number(jnum(leg, "los_lost_m"), 1, "m"),
                      Cell::number(100.0 * jnum(leg, "los_certified_share"), 0, "%"),
                      Cell::number(jnum(leg, "max_distance_m"), 0, "m"), Cell::number(jnum(leg, "beyond_vlos_m"), 1, "m"),
                      Cell::number(100.0 * jnum(leg, "fresnel_share"), 1, "%")});
    }
    if (!rows.empty())
      o << table_html({"from", "to", "length", "in sight", "lost", "certified", "farthest", "beyond VLOS", "Fresnel clear"}, rows,
                      "sortable sight");
  }
  if (j.contains("rth") && j["rth"].is_object()) {
    const json& r = j["rth"];
    const json home = r.value("home", json::object());
    const json worst = r.value("worst", json::object());
    const json at = worst.value("at", json::array());
    o << "<h4>Return to home</h4><p>" << rth_text(r) << ". Behaviour " << jstr(r, "behaviour") << ", clearance "
      << fixed(jnum(r, "clearance_m"), 1) << " m, home " << jstr(home, "source") << ".";
    if (at.size() == 3 && jnum(r, "unsafe_share") > 0)
      o << fmt::format(" Worst from ({:.1f}, {:.1f}, {:.1f}) on leg {}: the way home needs {} m above home{}.",
                       at[0].get<double>(), at[1].get<double>(), at[2].get<double>(), fixed(jnum(worst, "leg") + 1, 0),
                       fixed(jnum(worst, "safe_rth_altitude_m"), 1),
                       worst.value("climb_blocked", false) ? " (and something above it blocks the climb)" : "");
    o << "</p>";
  }
  return o.str();
}

}  // namespace vantage::report::detail
