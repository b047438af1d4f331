#include "vantage/report/facade_render.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "vantage/core/error.hpp"
#include "vantage/core/parallel.hpp"
#include "vantage/coverage/surface_target.hpp"
#include "vantage/io/atomic_file.hpp"
#include "vantage/report/coverage_ply.hpp"

namespace vantage::report {

namespace {
constexpr int kHeaderPx = 40, kLegendPx = 34, kMarginPx = 12;
// Shading keeps a floor so that walls turned from the light still show their colour.
constexpr double kAmbient = 0.45;
const cv::Vec3b kSky(250, 250, 250);
const cv::Vec3b kOther(185, 185, 185);  // geometry that is not a target (a DEM)

cv::Vec3b bgr(const std::array<std::uint8_t, 3>& rgb) { return {rgb[2], rgb[1], rgb[0]}; }

void render_panel(const FacadeRenderInput& in, const std::vector<std::uint64_t>& face_offsets, double heading_deg, cv::Mat& panel,
                  const std::string& label) {
  const Aabb3& b = in.scene->bounds();
  const Vec3 centre = 0.5 * (b.min + b.max);
  const camera::CameraAxes v = camera::axes_of({centre, {heading_deg, -in.elevation_deg, 0.0}});
  double xl = INFINITY, xh = -INFINITY, yl = INFINITY, yh = -INFINITY;
  std::vector<Vec3> pts;
  for (int k = 0; k < 8; ++k)
    pts.emplace_back(k & 1 ? b.max.x() : b.min.x(), k & 2 ? b.max.y() : b.min.y(), k & 4 ? b.max.z() : b.min.z());
  // Fitted to the scene, not the cameras: a wide block of cameras would shrink the buildings to
  // a few pixels; cameras outside the frame are clipped.
  for (const Vec3& p : pts) {
    const Vec3 d = p - centre;
    xl = std::min(xl, d.dot(v.right)), xh = std::max(xh, d.dot(v.right));
    yl = std::min(yl, d.dot(v.up)), yh = std::max(yh, d.dot(v.up));
  }
  const int w = panel.cols, h = panel.rows - kLegendPx;
  const double scale = std::min((w - 2 * kMarginPx) / std::max(xh - xl, 1e-6), (h - 2 * kMarginPx) / std::max(yh - yl, 1e-6));
  const double cx = 0.5 * (xl + xh), cy = 0.5 * (yl + yh);
  const double back = (b.max - b.min).norm() + 10.0;
  double reach = back;
  for (const auto& c : in.cameras) reach = std::max(reach, std::fabs((c.position - centre).dot(v.forward)) + back);
  const Vec3 light = (-v.forward + 0.6 * v.right + 0.8 * Vec3::UnitZ()).normalized();
  const auto& first = *in.mesh_first_face;
  const auto& counts = *in.sample_count;
  const auto& mesh = *in.mesh;
  parallel_for(static_cast<std::size_t>(h), 8, [&](std::size_t r0, std::size_t r1) {
    for (std::size_t r = r0; r < r1; ++r)
      for (int col = 0; col < w; ++col) {
        const double x = cx + (col + 0.5 - 0.5 * w) / scale, y = cy - (static_cast<double>(r) + 0.5 - 0.5 * h) / scale;
        const Vec3 o = centre + x * v.right + y * v.up - reach * v.forward;
        const auto hit = in.scene->closest_hit(o, v.forward, 2.0 * reach);
        cv::Vec3b colour = kSky;
        if (hit) {
          colour = kOther;
          if (hit->geometry < first.size()) {
            const std::size_t f = first[hit->geometry] + hit->primitive;
            if (f < mesh.triangles.size()) {
              const auto& tri = mesh.triangles[f];
              const Vec3 &a = mesh.vertices[tri[0]], &e1 = mesh.vertices[tri[1]] - a, &e2 = mesh.vertices[tri[2]] - a;
              // Barycentric weights of the hit by least squares on the triangle's plane.
              const Vec3 d = hit->position - a;
              const double d11 = e1.dot(e1), d12 = e1.dot(e2), d22 = e2.dot(e2), det = d11 * d22 - d12 * d12;
              const double b1 = det > 0 ? (d22 * d.dot(e1) - d12 * d.dot(e2)) / det : 0.0;
              const double b2 = det > 0 ? (d11 * d.dot(e2) - d12 * d.dot(e1)) / det : 0.0;
              const std::int64_t s = coverage::surface_sample_of(face_offsets, static_cast<std::uint32_t>(f), b1, b2);
              if (s >= 0) colour = bgr(multiplicity_rgb(counts[static_cast<std::size_t>(s)]));
            }
          }
          const double shade = kAmbient + (1.0 - kAmbient) * std::max(0.0, hit->normal.dot(light));
          for (int k = 0; k < 3; ++k) colour[k] = static_cast<std::uint8_t>(std::min(255.0, colour[k] * shade));
        }
        panel.at<cv::Vec3b>(static_cast<int>(r), col) = colour;
      }
  });
  auto to_px = [&](const Vec3& p) {
    const Vec3 d = p - centre;
    return cv::Point(static_cast<int>(std::lround(0.5 * w + (d.dot(v.right) - cx) * scale)),
                     static_cast<int>(std::lround(0.5 * h - (d.dot(v.up) - cy) * scale)));
  };
  // Each camera: a dot and a tick along its optical axis (10 % of the view's size).
  const double tick = 0.1 * std::max(xh - xl, yh - yl);
  for (const auto& c : in.cameras) {
    const camera::CameraAxes a = camera::axes_of(c);
    const cv::Point p = to_px(c.position);
    cv::line(panel, p, to_px(c.position + tick * a.forward), cv::Scalar(150, 60, 20), 1, cv::LINE_AA);
    cv::circle(panel, p, 3, cv::Scalar(150, 60, 20), cv::FILLED, cv::LINE_AA);
  }
  cv::putText(panel, label, {8, 20}, cv::FONT_HERSHEY_SIMPLEX, 0.55, cv::Scalar(40, 40, 40), 1, cv::LINE_AA);
  // Legend under the view.
  int x = 8;
  const int y = panel.rows - kLegendPx + 10;
  const std::pair<const char*, cv::Vec3b> items[] = {{"unseen", bgr(multiplicity_rgb(0))},
                                                     {"1 camera", bgr(multiplicity_rgb(1))},
                                                     {"2 cameras", bgr(multiplicity_rgb(2))},
                                                     {"3+ cameras", bgr(multiplicity_rgb(3))},
                                                     {"not a target", kOther}};
  for (const auto& [text, c] : items) {
    cv::rectangle(panel, {x, y}, {x + 16, y + 14}, cv::Scalar(c[0], c[1], c[2]), cv::FILLED);
    cv::rectangle(panel, {x, y}, {x + 16, y + 14}, cv::Scalar(90, 90, 90), 1);
    cv::putText(panel, text, {x + 22, y + 12}, cv::FONT_HERSHEY_SIMPLEX, 0.45, cv::Scalar(40, 40, 40), 1, cv::LINE_AA);
    x += 32 + 9 * static_cast<int>(std::string(text).size());
  }
  cv::circle(panel, {x + 6, y + 7}, 3, cv::Scalar(150, 60, 20), cv::FILLED, cv::LINE_AA);
  cv::putText(panel, "camera (tick: view)", {x + 14, y + 12}, cv::FONT_HERSHEY_SIMPLEX, 0.45, cv::Scalar(40, 40, 40), 1,
              cv::LINE_AA);
}
}  // namespace

void write_facades_png(const std::string& path, const FacadeRenderInput& in) {
  if (!in.scene || !in.mesh_first_face || !in.mesh || !in.target || !in.sample_count)
    throw Error(ErrorCategory::kInternal, "write_facades_png: scene, mesh, target and counts are required");
  const std::vector<std::uint64_t> offsets = coverage::surface_face_offsets(*in.target);
  cv::Mat img(kHeaderPx + in.panel_height_px, 2 * in.panel_width_px, CV_8UC3, cv::Scalar(255, 255, 255));
  cv::Mat left = img(cv::Rect(0, kHeaderPx, in.panel_width_px, in.panel_height_px));
  cv::Mat right = img(cv::Rect(in.panel_width_px, kHeaderPx, in.panel_width_px, in.panel_height_px));
  // Heading 45°: looking north-east, i.e. seen from the south-west.
  render_panel(in, offsets, 45.0, left, fmt::format("from the south-west, {:.0f} deg down", in.elevation_deg));
  render_panel(in, offsets, 225.0, right, fmt::format("from the north-east, {:.0f} deg down", in.elevation_deg));
  cv::line(img, {in.panel_width_px, kHeaderPx}, {in.panel_width_px, img.rows}, cv::Scalar(160, 160, 160), 1);
  cv::putText(img, in.title, {10, 27}, cv::FONT_HERSHEY_SIMPLEX, 0.65, cv::Scalar(30, 30, 30), 1, cv::LINE_AA);
  std::vector<unsigned char> png;
  if (!cv::imencode(".png", img, png)) throw Error(ErrorCategory::kIo, "cannot encode " + path);
  io::write_file_atomically(path, [&](std::ostream& out) {
    out.write(reinterpret_cast<const char*>(png.data()), static_cast<std::streamsize>(png.size()));
  });
}

}  // namespace vantage::report
