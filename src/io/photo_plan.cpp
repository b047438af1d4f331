#include "vantage/io/photo_plan.hpp"

#include <array>
#include <vector>

namespace vantage::io {

namespace {
constexpr int kMavCmdImageStartCapture = 2000;
constexpr int kMavCmdNavReturnToLaunch = 20;
constexpr int kMavFrameMission = 2;  // MAV_FRAME_MISSION: a command without a position

PlanItem command_item(int command, std::array<double, 7> params) {
  PlanItem c;
  c.mav_command = command;
  c.mav_params = params;
  c.mav_frame = kMavFrameMission;
  return c;
}
}  // namespace

void add_photo_at_each_waypoint(FlightPlan& plan, PlanFormat format, bool return_home) {
  const bool mavlink = format == PlanFormat::kQgcPlan || format == PlanFormat::kWpl;
  if (format == PlanFormat::kLitchiCsv || format == PlanFormat::kDjiWpml) {
    for (PlanItem& item : plan.items)
      if (item.has_position()) item.camera_actions.push_back({CameraAction::Kind::kPhoto, 0});
    return;
  }
  if (!mavlink) return;
  std::vector<PlanItem> items;
  items.reserve(2 * plan.items.size() + 1);
  for (PlanItem& item : plan.items) {
    const bool position = item.has_position();
    items.push_back(std::move(item));
    // Param 3 = 1: one image (interval 0), camera id 0 (all cameras), as QGC's hover-and-capture writes it.
    if (position) items.push_back(command_item(kMavCmdImageStartCapture, {0, 0, 1, 0, 0, 0, 0}));
  }
  if (return_home) items.push_back(command_item(kMavCmdNavReturnToLaunch, {0, 0, 0, 0, 0, 0, 0}));
  plan.items = std::move(items);
}

}  // namespace vantage::io
