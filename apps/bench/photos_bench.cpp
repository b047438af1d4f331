// vantage bench --photos: reading the metadata of a day's photos (issue 28: 2000 photos ≤ 2 s on
// one core). The photos are written first (small JPEGs with a drone's EXIF GPS and DJI XMP) under
// the temporary directory and removed after; the pixels are never decoded.
#include <fmt/core.h>
#include <sys/resource.h>
#include <unistd.h>

#include <filesystem>
#include <system_error>
#include <vector>

#include "bench.hpp"
#include "bench_support.hpp"
#include "vantage/io/photos.hpp"

namespace vantage::bench {
namespace fs = std::filesystem;

namespace {
// CPU seconds (user + system) of this process and of its waited-for children: on a shared machine
// the wall clock measures the neighbours too; one core's work is this.
double cpu_seconds_with_children() {
  double s = 0.0;
  for (const int who : {RUSAGE_SELF, RUSAGE_CHILDREN}) {
    rusage u{};
    ::getrusage(who, &u);
    s += double(u.ru_utime.tv_sec + u.ru_stime.tv_sec) + 1e-6 * double(u.ru_utime.tv_usec + u.ru_stime.tv_usec);
  }
  return s;
}
}  // namespace

void run_photos_bench(const PhotosBenchOptions& o) {
  const fs::path dir = fs::temp_directory_path() / fmt::format("vantage_bench_photos_{}", ::getpid());
  std::error_code ec;
  fs::remove_all(dir, ec);
  fs::create_directories(dir);
  // A lawnmower of photos 10 m apart at 60 m, as a survey leaves them.
  for (int k = 0; k < o.photos; ++k) {
    io::PhotoMetadata m;
    m.xy = Vec2(8.5 + 1e-4 * (k % 50), 47.3 + 1e-4 * (k / 50));
    m.gps_altitude_m = 560.0, m.relative_altitude_m = 60.0, m.absolute_altitude_m = 561.2;
    m.yaw_deg = (k / 50) % 2 ? 270.0 : 90.0, m.pitch_deg = -90.0, m.roll_deg = 0.0;
    m.time = fmt::format("2026-06-01T10:{:02d}:{:02d}", (k / 60) % 60, k % 60);
    m.focal_mm = 8.8, m.focal_35mm = 24, m.width_px = 5472, m.height_px = 3648, m.make = "DJI", m.model = "FC6310";
    io::write_geotagged_jpeg((dir / fmt::format("DJI_{:04d}.JPG", k)).string(), m);
  }
  std::vector<std::string> files;
  io::PhotoReadResult r;
  const double list_s = median_seconds(o.repeats, [&] { files = io::find_photo_files(dir.string(), io::kDefaultPhotoGlobs); });
  double cpu0 = cpu_seconds_with_children();
  const double isolated_s = median_seconds(o.repeats, [&] { r = io::read_photo_files(files); });
  const double isolated_cpu_s = (cpu_seconds_with_children() - cpu0) / o.repeats;
  // The same reads in this process, without the isolating children: what the isolation costs.
  cpu0 = cpu_seconds_with_children();
  const double direct_s = median_seconds(o.repeats, [&] {
    for (const auto& f : files) (void)io::read_photo_metadata(f);
  });
  const double direct_cpu_s = (cpu_seconds_with_children() - cpu0) / o.repeats;
  fs::remove_all(dir, ec);
  fmt::print("photos: {} files ({} read, {} skipped), metadata only\n", files.size(), r.photos.size(), r.skipped.size());
  fmt::print(
      "  listing {:.3f} s; reading isolated ({} per child): wall {:.3f} s, CPU {:.3f} s = {:.0f} photos per CPU second "
      "(target <= 2 s for 2000 on one core)\n",
      list_s, io::kPhotoBatch, isolated_s, isolated_cpu_s, files.size() / isolated_cpu_s);
  fmt::print("  in-process: wall {:.3f} s, CPU {:.3f} s; isolation costs x{:.2f} CPU (medians of {} runs; CPU: means)\n",
             direct_s, direct_cpu_s, isolated_cpu_s / direct_cpu_s, o.repeats);
}

}  // namespace vantage::bench
