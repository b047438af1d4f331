// k-means clusters of waypoints (the clusters of the csa tour).
#include "vantage/plan/tour/clusters.hpp"

#include <gtest/gtest.h>

#include <set>

#include "vantage/core/error.hpp"
#include "vantage/core/rng.hpp"

using namespace vantage;
using namespace vantage::plan::tour;

namespace {

// `per` seeded points uniform in a disc of radius 50 m around each centre, blob by blob.
std::vector<Vec2> blobs(const std::vector<Vec2>& centres, int per, std::uint64_t seed) {
  Rng rng(seed);
  std::vector<Vec2> pts;
  for (const Vec2& c : centres)
    for (int i = 0; i < per; ++i) {
      const double r = 50.0 * std::sqrt(rng.uniform01()), a = rng.uniform(0, 2 * M_PI);
      pts.push_back(c + r * Vec2(std::cos(a), std::sin(a)));
    }
  return pts;
}

}  // namespace

TEST(Clusters, ThreeSeparatedBlobsAreFoundExactly) {
  const int per = 40;
  const auto pts = blobs({{0, 0}, {2000, 0}, {1000, 1500}}, per, 3);
  for (std::uint64_t seed : {1u, 2u, 3u, 4u, 5u}) {
    const std::vector<int> label = kmeans_clusters(pts, 3, seed);
    ASSERT_EQ(label.size(), pts.size());
    std::set<int> blob_labels;
    for (int b = 0; b < 3; ++b) {
      for (int i = 0; i < per; ++i) EXPECT_EQ(label[b * per + i], label[b * per]) << "seed " << seed;
      blob_labels.insert(label[b * per]);
    }
    EXPECT_EQ(blob_labels, (std::set<int>{0, 1, 2}));
    EXPECT_EQ(label[0], 0);  // numbered by first appearance
    EXPECT_EQ(kmeans_clusters(pts, 3, seed), label);
  }
}

TEST(Clusters, LloydConvergesEveryPointIsNearestToItsOwnCentroid) {
  Rng rng(11);
  std::vector<Vec2> pts;
  for (int i = 0; i < 300; ++i) pts.emplace_back(rng.uniform(0, 1000), rng.uniform(0, 1000));
  const int k = 9;
  const std::vector<int> label = kmeans_clusters(pts, k, 7);
  std::vector<Vec2> centroid(k, Vec2::Zero());
  std::vector<int> count(k, 0);
  for (std::size_t i = 0; i < pts.size(); ++i) centroid[label[i]] += pts[i], ++count[label[i]];
  for (int j = 0; j < k; ++j) {
    ASSERT_GT(count[j], 0);
    centroid[j] /= count[j];
  }
  for (std::size_t i = 0; i < pts.size(); ++i)
    for (int j = 0; j < k; ++j)
      EXPECT_LE((pts[i] - centroid[label[i]]).norm(), (pts[i] - centroid[j]).norm() + 1e-9) << "point " << i;
}

TEST(Clusters, NoClusterIsEmptyEvenWhenPointsCoincide) {
  const std::vector<Vec2> pts{{0, 0}, {0, 0}, {0, 0}, {10, 0}, {10, 0}};
  for (int k = 1; k <= 5; ++k) {
    const std::vector<int> label = kmeans_clusters(pts, k, 1);
    EXPECT_EQ(std::set<int>(label.begin(), label.end()).size(), static_cast<std::size_t>(k));
  }
}

TEST(Clusters, BadCountOrCoordinateIsRefused) {
  const std::vector<Vec2> pts{{0, 0}, {1, 0}, {2, 0}};
  for (int k : {0, 4}) {
    try {
      kmeans_clusters(pts, k, 1);
      ADD_FAILURE() << "k " << k << " accepted";
    } catch (const Error& e) {
      EXPECT_STREQ(e.what(), "`clusters` must be between 1 and the number of waypoints (3)");
      EXPECT_EQ(e.category(), ErrorCategory::kUsage);
    }
  }
  const std::vector<Vec2> bad{{0, 0}, {1, 0}, {2, std::nan("")}};
  EXPECT_THROW(kmeans_clusters(bad, 2, 1), Error);
}
