// ZIP containers (KMZ, DJI WPML) through libzip.
#include <zip.h>

#include <fmt/format.h>
#include <algorithm>
#include <array>
#include <filesystem>
#include <memory>

#include "io/flight_plan/formats.hpp"
#include "vantage/core/budget.hpp"
#include "vantage/core/error.hpp"
#include "vantage/core/isolated.hpp"

namespace vantage::io::detail {
namespace {

struct ArchiveCloser {
  void operator()(zip_t* z) const { zip_discard(z); }  // read-only use: nothing to write back
};
using Archive = std::unique_ptr<zip_t, ArchiveCloser>;

Archive open_for_reading(const std::string& path) {
  int err = 0;
  zip_t* z = zip_open(path.c_str(), ZIP_RDONLY, &err);
  if (!z) {
    if (err == ZIP_ER_OPEN || err == ZIP_ER_NOENT || err == ZIP_ER_READ) throw_io_error(path, "cannot open for reading");
    zip_error_t error;
    zip_error_init_with_code(&error, err);
    const std::string what = zip_error_strerror(&error);
    zip_error_fini(&error);
    throw_input_error(path, 0, "not a readable ZIP (KMZ) archive: " + what);
  }
  return Archive(z);
}

// Inflate 64 KB at a time; look at the memory budget every 16 MB of output.
constexpr std::size_t kInflateChunk = 64 << 10;
constexpr std::size_t kCheckEvery = 16 << 20;
// The most an entry is inflated to: kInflateRatio times the archive's size, and never less than
// kInflateFloor. Plan XML deflates 5-30 times (coordinates and repeated tags); 100 leaves room
// for the most repetitive plan, while a bomb (deflate reaches 1000:1) stops at a size
// proportional to what the user handed in. The floor keeps small archives of long plans readable.
constexpr double kInflateRatio = 100.0;
constexpr double kInflateFloor = 64.0 * (1 << 20);

}  // namespace

bool looks_like_zip(const std::string& bytes) { return bytes.rfind("PK\x03\x04", 0) == 0; }

std::vector<std::string> zip_entry_names(const std::string& path) {
  Archive z = open_for_reading(path);
  std::vector<std::string> names;
  const zip_int64_t n = zip_get_num_entries(z.get(), 0);
  for (zip_int64_t i = 0; i < n; ++i) {
    if (const char* name = zip_get_name(z.get(), static_cast<zip_uint64_t>(i), ZIP_FL_ENC_GUESS)) names.emplace_back(name);
  }
  return names;
}

std::string read_zip_entry(const std::string& path, const std::string& entry, const Budget& budget) {
  Archive z = open_for_reading(path);
  zip_stat_t st;
  zip_stat_init(&st);
  if (zip_stat(z.get(), entry.c_str(), 0, &st) != 0 || !(st.valid & ZIP_STAT_SIZE)) {
    throw_input_error(path, 0, "archive has no entry '" + entry + "'");
  }
  zip_file_t* f = zip_fopen(z.get(), entry.c_str(), 0);
  if (!f) throw_input_error(path, 0, "cannot open archive entry '" + entry + "': " + zip_strerror(z.get()));
  // The declared size is the archive's word, not a fact (a 4 KB file can claim 4 GiB, a 1 MB bomb
  // inflates to 2 GB): inflate in bounded chunks and check the budget as the entry grows.
  std::unique_ptr<zip_file_t, decltype(&zip_fclose)> file(f, &zip_fclose);
  std::string data;
  std::array<char, kInflateChunk> chunk;
  std::size_t checked = 0;
  std::error_code ec;
  const double archive_bytes = static_cast<double>(std::filesystem::file_size(path, ec));
  const double ceiling = std::max(kInflateFloor, kInflateRatio * (ec ? 0.0 : archive_bytes));
  while (true) {
    const zip_int64_t got = zip_fread(file.get(), chunk.data(), chunk.size());
    if (got < 0) throw_input_error(path, 0, "cannot read archive entry '" + printable_excerpt(entry) + "'");
    if (got == 0) break;
    if (static_cast<double>(data.size()) + static_cast<double>(got) > ceiling)
      throw_input_error(path, 0,
                        "archive entry '" + printable_excerpt(entry) + "' inflates past " + size_text(ceiling) + ", " +
                            fmt::format("{:g}", kInflateRatio) + " times the archive's " + size_text(archive_bytes) +
                            " (and at least " + size_text(kInflateFloor) +
                            "): no plan compresses that far; a ZIP bomb? "
                            "(unzip it and pass the .kml if it is a plan)");
    data.append(chunk.data(), static_cast<std::size_t>(got));
    if (data.size() >= checked + kCheckEvery) {
      checked = data.size();
      // Twice the size: the string's next growth and the parser's copy.
      budget.check_memory(
          2.0 * static_cast<double>(data.size()),
          path + ": archive entry '" + printable_excerpt(entry) + "' (inflated so far " + size_text(double(data.size())) + ")");
    }
  }
  if (data.size() != st.size)
    throw_input_error(path, 0, "archive entry '" + printable_excerpt(entry) + "' is not the size it declares");
  return data;
}

void write_zip(const std::string& path, const std::vector<std::pair<std::string, std::string>>& entries) {
  int err = 0;
  zip_t* z = zip_open(path.c_str(), ZIP_CREATE | ZIP_TRUNCATE, &err);
  if (!z) throw_io_error(path, "cannot create ZIP archive");
  for (const auto& [name, data] : entries) {
    // The buffers stay alive until zip_close, which is when libzip reads them.
    zip_source_t* src = zip_source_buffer(z, data.data(), data.size(), 0);
    if (!src || zip_file_add(z, name.c_str(), src, ZIP_FL_OVERWRITE | ZIP_FL_ENC_UTF_8) < 0) {
      if (src) zip_source_free(src);
      const std::string what = zip_strerror(z);
      zip_discard(z);
      throw_io_error(path, "cannot add '" + name + "' to ZIP: " + what);
    }
  }
  if (zip_close(z) != 0) {
    const std::string what = zip_strerror(z);
    zip_discard(z);
    throw_io_error(path, "cannot write ZIP: " + what);
  }
}

}  // namespace vantage::io::detail
