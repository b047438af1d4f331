// GSD maps: the shared colour scale and the checks of write_gsd_map.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>

#include "support/scenes.hpp"
#include "vantage/core/error.hpp"
#include "vantage/coverage/sampling.hpp"
#include "vantage/report/gsd_map.hpp"

using namespace vantage;

TEST(GsdMap, ScaleSpansTheFinestToThe99thPercentileOfBothPlans) {
  // 1..100 cm in one plan and 0.5 cm plus unseen samples in the other: the scale starts at the
  // finest of both and ends at the 99th percentile of the 101 seen values (index 99: 99 cm).
  std::vector<float> a, b{0.5f, std::numeric_limits<float>::infinity()};
  for (int k = 1; k <= 100; ++k) a.push_back(static_cast<float>(k));
  const auto [lo, hi] = report::gsd_scale({a, b});
  EXPECT_DOUBLE_EQ(lo, 0.5);
  EXPECT_DOUBLE_EQ(hi, 99.0);
  const std::vector<float> none{std::numeric_limits<float>::infinity()};
  const auto [lo0, hi0] = report::gsd_scale({none});
  EXPECT_DOUBLE_EQ(lo0, 0.0);
  EXPECT_DOUBLE_EQ(hi0, 1.0);
}

TEST(GsdMap, WritesAPngAndRefusesAMismatchedGsdList) {
  scene::Scene scene;
  scene.add_mesh(vantage::testing::plane_mesh(0, 0, 40, 2));
  scene.commit();
  coverage::SamplingOptions so;
  so.resolution_m = 2.0;
  const auto target = coverage::build_raster_target(scene, so);
  report::GsdMapInput in;
  in.target = &target;
  in.best_gsd_cm.assign(target.size(), 1.5f);
  in.best_gsd_cm[0] = std::numeric_limits<float>::infinity();
  in.waypoints = {Vec3(20, 20, 30)};
  in.scale_lo_cm = 1.0, in.scale_hi_cm = 2.0;
  const auto dir = vantage::testing::temp_dir("gsd_map");
  report::write_gsd_map(dir + "/gsd.png", in, dir + "/gsd.map.json");
  EXPECT_GT(std::filesystem::file_size(dir + "/gsd.png"), 1000u);
  // The sidecar: 1.5 cm falls in the third of four bins of 1 … 2 cm; the one unseen sample is
  // 1 of 400 equal cells (0.25 %) and the one hole, 4 m² at its centre; the waypoint numbered 1.
  const auto j = nlohmann::json::parse(std::ifstream(dir + "/gsd.map.json"));
  ASSERT_EQ(target.size(), 400u);
  ASSERT_EQ(j["legend"].size(), 7u);
  EXPECT_EQ(j["legend"][3]["text"], "1.50 – 1.75 cm");
  EXPECT_EQ(j["legend"][3]["value"], "99.8 %");
  EXPECT_EQ(j["legend"][1]["value"], "0.0 %");
  EXPECT_EQ(j["legend"][4]["text"], "≥ 1.75 cm");
  EXPECT_EQ(j["legend"][5]["text"], "never seen");
  EXPECT_EQ(j["legend"][5]["value"], "0.2 %");  // 0.25 % to one decimal, rounded to even
  ASSERT_EQ(j["holes"].size(), 1u);
  EXPECT_EQ(j["hole_count"], 1);
  EXPECT_DOUBLE_EQ(j["holes"][0]["area_m2"].get<double>(), 4.0);
  const Vec2 c = target.cell_centre(target.cell[0] % target.nx, target.cell[0] / target.nx);
  EXPECT_DOUBLE_EQ(j["holes"][0]["centroid"][0].get<double>(), c.x());
  EXPECT_DOUBLE_EQ(j["holes"][0]["centroid"][1].get<double>(), c.y());
  ASSERT_EQ(j["waypoints"].size(), 1u);
  EXPECT_EQ(j["waypoints"][0]["number"], 1);
  EXPECT_EQ(j["map_px"].size(), 4u);
  EXPECT_EQ(j["extent"][2].get<double>(), target.x0 + target.nx * target.resolution_m);
  in.best_gsd_cm.pop_back();
  EXPECT_THROW(report::write_gsd_map(dir + "/bad.png", in), Error);
  EXPECT_FALSE(std::filesystem::exists(dir + "/bad.png"));
}
