#include "parameter_flags.hpp"

#include <algorithm>
#include <iterator>

namespace vantage::cli {
namespace {

struct ParameterFlag {
  const char* parameter;
  const char* flag;
};

// Every parameter a library error names (tests/core/error_parameters_test.cpp checks that each
// one in src/ is here), sorted by name. Several parameters may map to one flag (speed and
// speed_mps: the field and the option it binds).
constexpr ParameterFlag kParameterFlags[] = {
    {"a_hor", "--a-hor"},
    {"a_ver", "--a-ver"},
    {"absolute", "--absolute"},
    {"along_track", "--along-track"},
    {"along_track_m", "--along-track"},
    {"altitude", "--altitude"},
    {"altitude_default", "--altitude-default"},
    {"area", "--area"},
    {"area_crs", "--area-crs"},
    {"boundary_samples", "--boundary-samples"},
    {"camera_fov", "--camera-fov"},
    {"camera_preset", "--camera-preset"},
    {"cameras", "--cameras"},
    {"candidate_spacing", "--candidate-spacing"},
    {"clearance", "--clearance"},
    {"clearance_m", "--clearance"},
    {"clusters", "--clusters"},
    {"coverage_tolerance", "--coverage-tolerance"},
    {"crs", "--crs"},
    {"delta", "--delta"},
    {"delta_m", "--delta"},
    {"delta_samples", "--delta-samples"},
    {"dem", "--dem"},
    {"ds_m", "--ds"},
    {"ea_generations", "--ea-generations"},
    {"ea_population", "--ea-population"},
    {"fleet", "--fleet"},
    {"focal_mm", "--focal"},
    {"ga_generations", "--ga-generations"},
    {"ga_population", "--ga-population"},
    {"gcps_crs", "--gcps-crs"},
    {"generations", "--generations"},
    {"gimbal_pitch", "--gimbal-pitch"},
    {"ground_margin", "--ground-margin"},
    {"gwo_iterations", "--gwo-iterations"},
    {"gwo_population", "--gwo-population"},
    {"heading", "--heading"},
    {"headings", "--headings"},
    {"height_tolerance", "--height-tolerance"},
    {"heights", "--heights"},
    {"hole_area_m2", "--hole-area"},
    {"home", "--home"},
    {"horizon_s", "--horizon"},
    {"image", "--image"},
    {"kml_relative", "--kml-relative"},
    {"lattice_trials", "--lattice-trials"},
    {"level_height", "--level-height"},
    {"level_height_m", "--level-height"},
    {"levels", "--levels"},
    {"loop", "--loop"},
    {"los_step", "--los-step"},
    {"margin_m", "--margin"},
    {"max_candidates", "--max-candidates"},
    {"max_gsd_cm", "--max-gsd"},
    {"max_gsd_ratio", "--max-gsd-ratio"},
    {"max_incidence", "--max-incidence"},
    {"max_memory", "--max-memory"},
    {"max_range_m", "--max-range"},
    {"max_seconds", "--max-seconds"},
    {"max_sweeps", "--max-sweeps"},
    {"max_uavs", "--max-uavs"},
    {"mesh", "--mesh"},
    {"method", "--method"},
    {"objective", "--objective"},
    {"obstacles", "--obstacles"},
    {"origin", "--origin"},
    {"out", "--out"},
    {"out_plan", "--out-plan"},
    {"photo_altitude", "--photo-altitude"},
    {"photos", "--photos"},
    {"photos_glob", "--photos-glob"},
    {"pitch_candidates", "--pitch-candidates"},
    {"pixel_pitch", "--pixel-pitch"},
    {"plan", "--plan"},
    {"plan_format", "--plan-format"},
    {"population", "--population"},
    {"radio_frequency", "--radio-frequency"},
    {"reach_incidence", "--reach-incidence"},
    {"reach_rays", "--reach-rays"},
    {"reach_zmin", "--reach-zmin"},
    {"recon_dmax", "--recon-dmax"},
    {"recon_target", "--recon-target"},
    {"relief_c", "--relief-c"},
    {"relief_c_m", "--relief-c"},
    {"resolution", "--resolution"},
    {"revisit", "--revisit"},
    {"rth", "--rth"},
    {"rth_altitude", "--rth-altitude"},
    {"scale", "--scale"},
    {"sensor", "--sensor"},
    {"separation", "--separation"},
    {"separation_m", "--separation"},
    {"speed", "--speed"},
    {"speed_mps", "--speed"},
    {"step", "--step"},
    {"target", "--target"},
    {"target_coverage", "--target-coverage"},
    {"tos_altitude", "--tos-altitude"},
    {"tos_altitude_m", "--tos-altitude"},
    {"turn_radius", "--turn-radius"},
    {"uavs", "--uavs"},
    {"up", "--up"},
    {"v_hor", "--v-hor"},
    {"v_ver", "--v-ver"},
    {"video_step_m", "--video-step"},
    {"vlos_max_distance", "--vlos-max-distance"},
    {"waypoints", "--waypoints"},
    {"z_step_m", "--z-step"},
    {"zmax", "--zmax"},
    {"zmax_m", "--zmax"},
    {"zmin", "--zmin"},
    {"zmin_m", "--zmin"},
};

bool is_name_char(char c) { return (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_'; }

}  // namespace

std::string flag_of_parameter(const std::string& parameter) {
  const auto* end = std::end(kParameterFlags);
  const auto* it = std::lower_bound(std::begin(kParameterFlags), end, parameter,
                                    [](const ParameterFlag& p, const std::string& name) { return p.parameter < name; });
  return it != end && it->parameter == parameter ? it->flag : "";
}

std::string with_cli_flags(const std::string& message) {
  std::string out;
  std::size_t at = 0;
  while (at < message.size()) {
    const std::size_t open = message.find('`', at);
    if (open == std::string::npos) break;
    std::size_t close = open + 1;
    while (close < message.size() && is_name_char(message[close])) ++close;
    const std::string flag =
        close < message.size() && message[close] == '`' ? flag_of_parameter(message.substr(open + 1, close - open - 1)) : "";
    if (flag.empty()) {
      out.append(message, at, open + 1 - at);
      at = open + 1;
      continue;
    }
    out.append(message, at, open - at).append(flag);
    at = close + 1;
  }
  return out.append(message, std::min(at, message.size()), std::string::npos);
}

}  // namespace vantage::cli
