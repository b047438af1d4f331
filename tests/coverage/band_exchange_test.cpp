#include "vantage/coverage/band_exchange.hpp"

#include <gtest/gtest.h>

#include <condition_variable>
#include <map>
#include <mutex>
#include <optional>
#include <string>
#include <thread>

#include "vantage/core/error.hpp"
#include "vantage/coverage/tiled_audit.hpp"
#include "vantage/geometry/procedural.hpp"

using namespace vantage;
using namespace vantage::coverage;

namespace {

// The ranks of a group as threads of this process: the same protocol as the MPI exchange
// (a worker's bands or its error reach rank 0 in the worker's order), without MPI.
struct Group {
  std::mutex m;
  std::condition_variable cv;
  std::map<int, std::vector<std::byte>> bands;  // band → bytes, sent and not yet received
  std::map<int, std::string> errors;            // rank → its error
  bool stop = false;
  std::optional<int> shared;
};

class ThreadExchange : public BandExchange {
 public:
  ThreadExchange(Group& g, int rank, int size) : g_(g), rank_(rank), size_(size) {}
  int rank() const override { return rank_; }
  int size() const override { return size_; }
  int share(int value) override {
    std::unique_lock lock(g_.m);
    if (rank_ == 0) {
      g_.shared = value;
      g_.cv.notify_all();
      return value;
    }
    g_.cv.wait(lock, [&] { return g_.shared || g_.stop; });
    if (!g_.shared) throw Error(ErrorCategory::kInternal, "stopped: rank 0 failed");
    return *g_.shared;
  }
  bool stop_requested() override {
    std::lock_guard lock(g_.m);
    return g_.stop;
  }
  void send(int band, const std::vector<std::byte>& payload) override {
    std::unique_lock lock(g_.m);
    g_.bands[band] = payload;
    g_.cv.notify_all();
    g_.cv.wait(lock, [&] { return !g_.bands.count(band) || g_.stop; });  // blocks until taken, as MPI_Send
  }
  std::vector<std::byte> receive(int band, int from) override {
    std::unique_lock lock(g_.m);
    g_.cv.wait(lock, [&] { return g_.bands.count(band) || g_.errors.count(from); });
    if (!g_.bands.count(band)) throw Error(ErrorCategory::kInput, "rank " + std::to_string(from) + ": " + g_.errors[from]);
    std::vector<std::byte> b = std::move(g_.bands[band]);
    g_.bands.erase(band);
    g_.cv.notify_all();
    return b;
  }
  void fail(const std::string& what) {
    std::lock_guard lock(g_.m);
    g_.errors[rank_] = what;
    g_.cv.notify_all();
  }

 private:
  Group& g_;
  int rank_, size_;
};

struct Case {
  scene::Scene scene;
  SamplingOptions sampling;
  std::vector<camera::Pose> cameras;
};

Case make_case() {
  Case c;
  geometry::CityParams p;
  p.size_x_m = 200, p.size_y_m = 180, p.triangles = 10'000, p.seed = 5;
  c.scene.add_mesh(geometry::make_city(p));
  c.scene.commit();
  geometry::Polygon poly;
  poly.outer = {{5, 5}, {195, 5}, {195, 175}, {5, 175}};
  c.sampling.area = geometry::MultiPolygon{{poly}};
  c.sampling.resolution_m = 1.0;
  for (int k = 0; k < 24; ++k) {
    camera::Pose pose;
    pose.position = Vec3(15.0 + 7.3 * k, 20.0 + 6.1 * ((k * 7) % 24), 45.0 + k % 5 * 6.0);
    c.cameras.push_back(pose);
  }
  return c;
}

// Runs the tiled audit on `ranks` threads; rank `failing` (if any) throws before its first band.
TiledCoverage run_group(const Case& c, int ranks, int rows, std::vector<std::vector<std::uint32_t>>* counts, int failing = -1) {
  Group g;
  std::optional<TiledCoverage> root;
  std::vector<std::thread> workers;
  for (int r = 1; r < ranks; ++r)
    workers.emplace_back([&, r] {
      ThreadExchange ex(g, r, ranks);
      try {
        if (r == failing) throw Error(ErrorCategory::kInput, "bad.obj: not a mesh");
        audit_raster_tiled(c.scene, c.sampling, c.cameras, VisibilityOptions{}, rows, {}, {}, &ex);
      } catch (const Error& e) {
        ex.fail(e.what());
      }
    });
  ThreadExchange ex0(g, 0, ranks);
  try {
    root = audit_raster_tiled(
        c.scene, c.sampling, c.cameras, VisibilityOptions{}, rows,
        [&](const Target&, const CoverageResult& r) { counts->push_back(plain_copy(r.count)); }, {}, &ex0);
  } catch (...) {
    {
      std::lock_guard lock(g.m);
      g.stop = true;
      g.cv.notify_all();
    }
    for (auto& w : workers) w.join();
    throw;
  }
  for (auto& w : workers) w.join();
  return *root;
}

}  // namespace

TEST(BandExchange, EncodedBandsDecodeToTheSameTargetAndResult) {
  const Case c = make_case();
  std::vector<Target> bands;
  std::vector<CoverageResult> results;
  audit_raster_tiled(c.scene, c.sampling, c.cameras, VisibilityOptions{}, 40, [&](const Target& t, const CoverageResult& r) {
    bands.push_back(t);
    results.push_back(r);
  });
  ASSERT_GE(bands.size(), 4u);
  for (std::size_t b = 0; b < bands.size(); ++b) {
    Target t;
    CoverageResult r;
    decode_band(encode_band(bands[b], results[b]), t, r);
    EXPECT_EQ(t.row0, bands[b].row0);
    EXPECT_EQ(t.x, bands[b].x);
    EXPECT_EQ(t.z, bands[b].z);
    EXPECT_EQ(t.area_m2, bands[b].area_m2);
    EXPECT_EQ(t.cell_sample, bands[b].cell_sample);
    EXPECT_EQ(r.count, results[b].count);
    EXPECT_EQ(r.best_gsd_cm, results[b].best_gsd_cm);
    EXPECT_EQ(r.camera_seen, results[b].camera_seen);
    ASSERT_EQ(r.camera_seen_area_sum.size(), results[b].camera_seen_area_sum.size());
    for (std::size_t k = 0; k < r.camera_seen_area_sum.size(); ++k)
      EXPECT_TRUE(r.camera_seen_area_sum[k] == results[b].camera_seen_area_sum[k]);
    EXPECT_EQ(r.rays_cast, results[b].rays_cast);
  }
  // Cut or corrupted bytes are an error, never a band read past its end.
  std::vector<std::byte> bytes = encode_band(bands[1], results[1]);
  Target t;
  CoverageResult r;
  for (std::size_t cut : {std::size_t{0}, std::size_t{7}, bytes.size() / 2, bytes.size() - 1}) {
    std::vector<std::byte> part(bytes.begin(), bytes.begin() + static_cast<std::ptrdiff_t>(cut));
    EXPECT_THROW(decode_band(part, t, r), Error) << cut;
  }
  bytes.push_back(std::byte{0});
  EXPECT_THROW(decode_band(bytes, t, r), Error);
}

TEST(BandExchange, TwoAndThreeRanksGiveTheOneProcessResult) {
  const Case c = make_case();
  std::vector<std::vector<std::uint32_t>> one_counts;
  const TiledCoverage one = run_group(c, 1, 12, &one_counts);
  ASSERT_GE(one.tiles, 14);
  for (int ranks : {2, 3}) {
    SCOPED_TRACE(ranks);
    std::vector<std::vector<std::uint32_t>> counts;
    const TiledCoverage many = run_group(c, ranks, 12, &counts);
    EXPECT_EQ(counts, one_counts);  // every band, in raster order, as one process traced it
    EXPECT_EQ(many.tiles, one.tiles);
    EXPECT_EQ(many.totals.camera_seen, one.totals.camera_seen);
    EXPECT_EQ(many.totals.camera_unique, one.totals.camera_unique);
    EXPECT_EQ(many.totals.camera_seen_area_m2, one.totals.camera_seen_area_m2);
    EXPECT_EQ(many.totals.camera_unique_area_m2, one.totals.camera_unique_area_m2);
    EXPECT_EQ(many.totals.rays_cast, one.totals.rays_cast);
    EXPECT_EQ(many.metrics.covered_area_m2, one.metrics.covered_area_m2);
    EXPECT_EQ(many.metrics.multiplicity_histogram_m2, one.metrics.multiplicity_histogram_m2);
    EXPECT_EQ(many.metrics.gsd_p95_cm, one.metrics.gsd_p95_cm);
    EXPECT_EQ(many.metrics.hole_count, one.metrics.hole_count);
    ASSERT_EQ(many.metrics.holes.size(), one.metrics.holes.size());
    for (std::size_t h = 0; h < one.metrics.holes.size(); ++h)
      EXPECT_EQ(many.metrics.holes[h].centroid.x(), one.metrics.holes[h].centroid.x());
  }
  EXPECT_GT(one.metrics.coverage, 0.2);
  EXPECT_LT(one.metrics.coverage, 0.999);
}

TEST(BandExchange, AFailedRankFailsRankZeroWithItsMessage) {
  const Case c = make_case();
  std::vector<std::vector<std::uint32_t>> counts;
  try {
    run_group(c, 3, 12, &counts, 2);
    FAIL() << "rank 0 finished although rank 2 failed";
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()), "rank 2: bad.obj: not a mesh");
  }
  // Rank 0 reduced no band past the first one it needed from rank 2.
  EXPECT_LE(counts.size(), 2u);
}

TEST(BandExchange, RanksCutTheRasterIntoAtLeastFourTilesEachByRankZerosChoice) {
  const Case c = make_case();
  std::vector<std::vector<std::uint32_t>> counts, one_counts;
  const TiledCoverage many = run_group(c, 3, 0, &counts);  // tile rows from the budget: all of 180 rows would fit
  EXPECT_GE(many.tiles, 12);
  EXPECT_EQ(many.rows_per_tile % 4, 0);
  const TiledCoverage one = run_group(c, 1, many.rows_per_tile, &one_counts);
  EXPECT_EQ(counts, one_counts);
  EXPECT_EQ(many.metrics.covered_area_m2, one.metrics.covered_area_m2);
}
