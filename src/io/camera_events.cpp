// Camera events: the plan replayed item by item, firing the camera as its triggers say.
#include "vantage/io/camera_events.hpp"

#include <fmt/format.h>
#include <cmath>

#include "io/flight_plan/formats.hpp"
#include "vantage/core/error.hpp"

namespace vantage::io {
namespace {

// MAVLink commands with a camera meaning (common.xml).
constexpr int kNavWaypoint = 16;
constexpr int kNavLoiterTime = 19;
constexpr int kDoChangeSpeed = 178;
constexpr int kDoDigicamControl = 203;
constexpr int kDoSetCamTriggDist = 206;
constexpr int kDoSetCamTriggInterval = 214;
constexpr int kImageStartCapture = 2000;
constexpr int kImageStopCapture = 2001;
constexpr int kDoTriggerControl = 2003;
constexpr int kVideoStartCapture = 2500;
constexpr int kVideoStopCapture = 2501;

// A trigger point this close beyond a leg's end still fires there: a plan in lat/lon printed to
// 1e-10° puts a waypoint only to ~10 µm (7 decimals: 1 cm), and a photo that misses a corner by
// ε lands √(2 d ε) into the next leg; a millimetre is far below what a GNSS trigger resolves.
constexpr double kTolerance_m = 1e-3;

bool is_camera_command(int c) {
  return c == kDoDigicamControl || c == kDoSetCamTriggDist || c == kDoSetCamTriggInterval || c == kImageStartCapture ||
         c == kImageStopCapture || c == kVideoStartCapture || c == kVideoStopCapture;
}

class Replay {
 public:
  Replay(const FlightPlan& plan, const CameraEventOptions& options) : plan_(plan), options_(options) {}

  void position(std::size_t item, const Vec3& p, const PlanItem& at) {
    if (!have_pos_) {
      // The mission's first waypoint: what was commanded before it fires here.
      arrive(at);
      have_pos_ = true;
      pos_ = p;
      if (dist_) dist_->last = p;
      for (const auto& [rule, index] : pending_) emit(p, rule, index);
      pending_.clear();
      return;
    }
    // A waypoint's own yaw (NAV_WAYPOINT param 4) holds at the waypoint; on the leg after it
    // the heading mode resumes.
    if (att_.yaw_source.rfind("NAV_WAYPOINT", 0) == 0) att_.yaw_deg.reset(), att_.yaw_source.clear();
    travel(item, p);
    pos_ = p;
    arrive(at);
  }

  void hold(double seconds) {
    if (!time_ || !(seconds > 0)) return;
    // Photos every interval while the aircraft stays put.
    double t = time_->interval_s - time_->since_s, last = 0.0;
    bool shot = false;
    while (t <= seconds + 1e-9 && time_->active()) {
      shoot_timed(pos_);
      last = t, shot = true;
      t += time_->interval_s;
    }
    time_->since_s = shot ? seconds - last : time_->since_s + seconds;
  }

  void photo(CameraRule rule, std::size_t item) {
    if (have_pos_) emit(pos_, rule, item);
    else pending_.emplace_back(rule, item);
  }

  void start_distance(std::size_t item, double d_m, bool immediately) {
    dist_ = Distance{d_m, item, pos_};
    if (immediately) photo(CameraRule::kDistance, item);
  }
  void stop_distance() { dist_.reset(); }

  void start_time(std::size_t item, double interval_s, long count, bool immediately) {
    time_ = Time{interval_s, item, 0.0, count > 0, count};
    if (immediately) {
      if (have_pos_) {
        shoot_timed(pos_);
      } else {
        pending_.emplace_back(CameraRule::kTime, item);
        --time_->left;
      }
    }
  }
  void stop_time() { time_.reset(); }

  void start_video(std::size_t item) {
    if (video_) return;
    video_ = Video{item, 0.0};
    photo(CameraRule::kVideo, item);
  }
  void stop_video() { video_.reset(); }

  void set_speed(double v) { speed_ = v; }

  // The attitude in force: a waypoint's own (its reader applied the format's state rules) …
  void arrive(const PlanItem& item) {
    mav_.apply(item);
    att_.yaw_deg = item.yaw_deg, att_.pitch_deg = item.pitch_deg, att_.roll_deg = item.roll_deg;
    att_.yaw_source = item.yaw_source, att_.pitch_source = item.pitch_source, att_.roll_source = item.roll_source;
  }
  // … changed by a MAVLink command between waypoints …
  void command(const PlanItem& item) {
    const std::string err = mav_.apply(item);
    if (!err.empty()) throw_input_error(plan_.source_path, 0, item.source_location + ": " + err);
    PlanItem probe;
    if (!mav_.fill(probe).empty()) return;  // reported by the reader at the next waypoint
    if (probe.yaw_deg && probe.yaw_source.rfind("NAV_WAYPOINT", 0) != 0)
      att_.yaw_deg = probe.yaw_deg, att_.yaw_source = probe.yaw_source;
    if (probe.pitch_deg) att_.pitch_deg = probe.pitch_deg, att_.pitch_source = probe.pitch_source;
    if (probe.roll_deg) att_.roll_deg = probe.roll_deg, att_.roll_source = probe.roll_source;
  }
  // … or by a Litchi / WPML action at a waypoint, in order with its photos.
  void turn(const CameraAction& a) {
    if (a.kind == CameraAction::Kind::kSetHeading) att_.yaw_deg = a.value, att_.yaw_source = a.source;
    if (a.kind == CameraAction::Kind::kSetPitch) att_.pitch_deg = a.value, att_.pitch_source = a.source;
  }

  CameraEvents finish() {
    const auto still_on = [&](std::size_t item, const char* what) {
      out_.notes.push_back(
          fmt::format("{} trigger set at {} is still on at the end of the mission; no positions after "
                      "the last waypoint are modelled",
                      what, plan_.items[item].source_location));
    };
    if (dist_) still_on(dist_->item, "the distance");
    if (time_ && time_->active()) still_on(time_->item, "the time");
    if (video_) still_on(video_->item, "video recording");
    return std::move(out_);
  }

 private:
  struct Distance {
    double d_m;
    std::size_t item;
    Vec3 last;  // where the last photo was taken (or the trigger was set)
  };
  struct Time {
    double interval_s;
    std::size_t item;
    double since_s = 0.0;  // since the last photo
    bool limited = false;  // IMAGE_START_CAPTURE with a total count
    long left = 0;         // photos still to take when limited
    bool active() const { return !limited || left > 0; }
  };
  struct Video {
    std::size_t item;
    double since_m;
  };

  void emit(const Vec3& p, CameraRule rule, std::size_t item) {
    CameraEvent e{
        p, rule, item, att_.yaw_deg, att_.pitch_deg, att_.roll_deg, att_.yaw_source, att_.pitch_source, att_.roll_source};
    // On a leg without a commanded heading the camera looks along the leg (a survey's transect).
    if (!e.yaw_deg && leg_yaw_deg_) e.yaw_deg = leg_yaw_deg_, e.yaw_source = "transect";
    out_.events.push_back(std::move(e));
    ++out_.counts[std::string(camera_rule_name(rule))];
  }
  void shoot_timed(const Vec3& p) {
    emit(p, CameraRule::kTime, time_->item);
    --time_->left;
    time_->since_s = 0.0;
  }

  double leg_speed(std::size_t item) const {
    if (speed_) return *speed_;
    if (plan_.items[item].speed_mps && *plan_.items[item].speed_mps > 0) return *plan_.items[item].speed_mps;
    if (plan_.speed_mps && *plan_.speed_mps > 0) return *plan_.speed_mps;
    if (options_.speed_mps) return *options_.speed_mps;
    throw_input_error(plan_.source_path, 0,
                      plan_.items[time_->item].source_location +
                          ": the camera is triggered by time but the plan states no speed; give `speed` M/S");
  }

  void travel(std::size_t item, const Vec3& b) {
    const Vec3 a = pos_;
    const double len = (b - a).norm();
    if (len <= 0.0) return;
    const Vec3 u = (b - a) / len;
    struct LegYaw {  // the leg's heading while its photos are placed
      std::optional<double>& y;
      ~LegYaw() { y.reset(); }
    } leg{leg_yaw_deg_};
    if (std::hypot(u.x(), u.y()) > 1e-9) {
      const double h = std::atan2(u.x(), u.y()) * 180.0 / M_PI;
      leg_yaw_deg_ = h < 0 ? h + 360.0 : h;
    }
    // Distance trigger: the next photo where the straight-line distance from the last one
    // reaches d (a chord across a corner, as the autopilot measures it).
    if (dist_) {
      const double d = dist_->d_m;
      double cursor = 0.0;
      for (;;) {
        const Vec3 w = a + cursor * u - dist_->last;
        const double wu = w.dot(u);
        const double disc = wu * wu - w.squaredNorm() + d * d;
        const double t = w.norm() >= d - kTolerance_m ? cursor : cursor - wu + std::sqrt(std::max(0.0, disc));
        if (t > len + kTolerance_m) break;
        const Vec3 p = a + std::min(t, len) * u;
        emit(p, CameraRule::kDistance, dist_->item);
        dist_->last = p;
        cursor = std::min(t, len);
        if (cursor >= len) break;
      }
    }
    if (time_ && time_->active()) {
      const double v = leg_speed(item);
      const double step = v * time_->interval_s;
      double s = (time_->interval_s - time_->since_s) * v, last = 0.0;
      bool shot = false;
      while (s <= len + kTolerance_m && time_->active()) {
        shoot_timed(a + std::min(s, len) * u);
        last = std::min(s, len), shot = true;
        s += step;
      }
      time_->since_s = shot ? (len - last) / v : time_->since_s + len / v;
    }
    if (video_) {
      double s = options_.video_step_m - video_->since_m, last = 0.0;
      bool shot = false;
      while (s <= len + kTolerance_m) {
        emit(a + std::min(s, len) * u, CameraRule::kVideo, video_->item);
        last = std::min(s, len), shot = true;
        s += options_.video_step_m;
      }
      video_->since_m = shot ? len - last : video_->since_m + len;
    }
  }

  const FlightPlan& plan_;
  const CameraEventOptions& options_;
  CameraEvents out_;
  bool have_pos_ = false;
  Vec3 pos_ = Vec3::Zero();
  std::optional<Distance> dist_;
  std::optional<Time> time_;
  std::optional<Video> video_;
  std::optional<double> speed_;
  std::vector<std::pair<CameraRule, std::size_t>> pending_;
  detail::MavAttitudeState mav_;
  Waypoint att_;  // only its angles and sources are used
  std::optional<double> leg_yaw_deg_;
};

double positive(const FlightPlan& plan, const PlanItem& item, double v, const char* what) {
  if (!std::isfinite(v) || v <= 0.0)
    throw_input_error(plan.source_path, 0, item.source_location + ": " + what + " must be a positive number");
  return v;
}

void run_command(Replay& r, const FlightPlan& plan, std::size_t i) {
  const PlanItem& item = plan.items[i];
  const auto& p = item.mav_params;
  r.command(item);
  switch (*item.mav_command) {
    case kDoChangeSpeed:
      if (std::isfinite(p[1]) && p[1] > 0.0) r.set_speed(p[1]);  // −1 / 0: unchanged
      break;
    case kDoSetCamTriggDist:
      if (p[0] == 0.0) {
        r.stop_distance();
      } else {
        r.start_distance(i, positive(plan, item, p[0], "DO_SET_CAM_TRIGG_DIST distance (param 1)"), p[2] == 1.0);
      }
      break;
    case kDoSetCamTriggInterval:
      // Cycle time in ms; −1 or 0 leave it unchanged.
      if (std::isfinite(p[0]) && p[0] > 0.0) r.start_time(i, p[0] / 1000.0, 0, false);
      break;
    case kImageStartCapture: {
      const double count = std::isfinite(p[2]) ? p[2] : 0.0;
      if (count < 0.0 || count > 1e9)
        throw_input_error(plan.source_path, 0, item.source_location + ": IMAGE_START_CAPTURE count (param 3) out of range");
      if (count == 1.0 || !(std::isfinite(p[1]) && p[1] > 0.0)) {
        r.photo(CameraRule::kPhoto, i);  // a single capture
      } else {
        r.start_time(i, p[1], static_cast<long>(count), true);
      }
      break;
    }
    case kImageStopCapture: r.stop_time(); break;
    case kDoTriggerControl:
      if (p[0] == 0.0) r.stop_distance(), r.stop_time();
      break;
    case kDoDigicamControl:
      if (std::isfinite(p[4]) && p[4] != 0.0) r.photo(CameraRule::kPhoto, i);  // param 5: shoot
      break;
    case kVideoStartCapture: r.start_video(i); break;
    case kVideoStopCapture: r.stop_video(); break;
    default: break;
  }
}

void run_actions(Replay& r, const FlightPlan& plan, std::size_t i) {
  const PlanItem& item = plan.items[i];
  for (const CameraAction& a : item.camera_actions) {
    switch (a.kind) {
      case CameraAction::Kind::kPhoto: r.photo(CameraRule::kPhoto, i); break;
      case CameraAction::Kind::kStartDistance:
        r.start_distance(i, positive(plan, item, a.value, "photo distance interval"), true);
        break;
      case CameraAction::Kind::kStartTime: r.start_time(i, positive(plan, item, a.value, "photo time interval"), 0, true); break;
      case CameraAction::Kind::kStopInterval:
        r.stop_distance();
        r.stop_time();
        break;
      case CameraAction::Kind::kStartVideo: r.start_video(i); break;
      case CameraAction::Kind::kStopVideo: r.stop_video(); break;
      case CameraAction::Kind::kHover: r.hold(a.value); break;
      case CameraAction::Kind::kSetHeading:
      case CameraAction::Kind::kSetPitch: r.turn(a); break;
    }
  }
}

}  // namespace

std::string_view camera_rule_name(CameraRule rule) {
  switch (rule) {
    case CameraRule::kWaypoint: return "waypoint";
    case CameraRule::kPhoto: return "photo";
    case CameraRule::kDistance: return "distance";
    case CameraRule::kTime: return "time";
    case CameraRule::kVideo: return "video";
    case CameraRule::kAlongTrack: return "along_track";
  }
  return "waypoint";
}

bool plan_has_camera_rules(const FlightPlan& plan) {
  for (const PlanItem& item : plan.items) {
    if (item.mav_command && is_camera_command(*item.mav_command)) return true;
    for (const CameraAction& a : item.camera_actions)
      if (a.kind != CameraAction::Kind::kHover && a.kind != CameraAction::Kind::kSetHeading &&
          a.kind != CameraAction::Kind::kSetPitch)
        return true;
  }
  return false;
}

CameraEvents plan_camera_events(const FlightPlan& plan, const std::vector<Waypoint>& waypoints, const ResolveReport& report,
                                const CameraEventOptions& options) {
  if (!(options.video_step_m > 0.0) || !std::isfinite(options.video_step_m))
    throw_usage_error("the video frame spacing must be a positive number of metres");
  if (report.waypoints.size() != waypoints.size())
    throw Error(ErrorCategory::kInternal, "plan_camera_events: report and waypoints disagree");
  std::vector<long> waypoint_of(plan.items.size(), -1);
  for (std::size_t k = 0; k < report.waypoints.size(); ++k) {
    if (report.waypoints[k].item_index >= plan.items.size())
      throw Error(ErrorCategory::kInternal, "plan_camera_events: report names an item the plan does not have");
    waypoint_of[report.waypoints[k].item_index] = static_cast<long>(k);
  }
  Replay r(plan, options);
  for (std::size_t i = 0; i < plan.items.size(); ++i) {
    const PlanItem& item = plan.items[i];
    if (waypoint_of[i] >= 0) {
      r.position(i, waypoints[static_cast<std::size_t>(waypoint_of[i])].position, item);
      // NAV_WAYPOINT and LOITER_TIME param 1: seconds the aircraft stays.
      if (item.mav_command && (*item.mav_command == kNavWaypoint || *item.mav_command == kNavLoiterTime) &&
          std::isfinite(item.mav_params[0]) && item.mav_params[0] > 0.0)
        r.hold(item.mav_params[0]);
      run_actions(r, plan, i);
    } else if (item.mav_command) {
      run_command(r, plan, i);
    } else {
      run_actions(r, plan, i);
    }
  }
  return r.finish();
}

}  // namespace vantage::io
