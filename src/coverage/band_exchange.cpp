#include "vantage/coverage/band_exchange.hpp"

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <type_traits>

#include "vantage/core/error.hpp"

namespace vantage::coverage {

namespace {

constexpr std::uint64_t kMagic = 0x76616e7462616e64;  // "vantband"

// Fields in a fixed order, each vector as its length and its elements' bytes: the ranks run the
// same binary on the same machine type, so the in-memory representation is the wire format.
class Writer {
 public:
  template <typename T>
  void put(const T& v) {
    static_assert(std::is_trivially_copyable_v<T>);
    const auto* p = reinterpret_cast<const std::byte*>(&v);
    out.insert(out.end(), p, p + sizeof(T));
  }
  template <typename T, typename A>
  void put(const std::vector<T, A>& v) {
    static_assert(std::is_trivially_copyable_v<T>);
    put(static_cast<std::uint64_t>(v.size()));
    const auto* p = reinterpret_cast<const std::byte*>(v.data());
    out.insert(out.end(), p, p + v.size() * sizeof(T));
  }
  void put(const std::vector<ExactSum>& v) {
    put(static_cast<std::uint64_t>(v.size()));
    for (const ExactSum& s : v) put(s.raw()), put(s.non_finite());
  }
  std::vector<std::byte> out;
};

class Reader {
 public:
  explicit Reader(const std::vector<std::byte>& b) : bytes_(b) {}
  template <typename T>
  void get(T& v) {
    static_assert(std::is_trivially_copyable_v<T>);
    need(sizeof(T));
    std::memcpy(&v, bytes_.data() + at_, sizeof(T));
    at_ += sizeof(T);
  }
  template <typename T, typename A>
  void get(std::vector<T, A>& v) {
    std::uint64_t n = 0;
    get(n);
    if (n > (bytes_.size() - at_) / sizeof(T)) fail();
    v.resize(n);
    std::memcpy(v.data(), bytes_.data() + at_, n * sizeof(T));
    at_ += n * sizeof(T);
  }
  void get(std::vector<ExactSum>& v) {
    std::uint64_t n = 0;
    get(n);
    if (n > (bytes_.size() - at_) / (sizeof(ExactSum::Int) + sizeof(std::uint64_t))) fail();
    v.resize(n);
    for (ExactSum& s : v) {
      ExactSum::Int raw = 0;
      std::uint64_t non_finite = 0;
      get(raw), get(non_finite);
      s = ExactSum::from_raw(raw, non_finite);
    }
  }
  bool done() const { return at_ == bytes_.size(); }
  [[noreturn]] static void fail() {
    throw Error(ErrorCategory::kInternal, "a band received from another rank is truncated or malformed");
  }

 private:
  void need(std::size_t n) const {
    if (n > bytes_.size() - at_) fail();
  }
  const std::vector<std::byte>& bytes_;
  std::size_t at_ = 0;
};

// Every field of a band, in the wire order (T: Target or const Target).
template <typename T, typename R, typename F>
void each_field(T& t, R& r, F&& f) {
  f(t.x0), f(t.y0), f(t.resolution_m), f(t.nx), f(t.ny), f(t.row0);
  f(t.cell_state), f(t.cell_sample);
  f(t.x), f(t.y), f(t.z), f(t.nx_), f(t.ny_), f(t.nz_), f(t.area_m2), f(t.cell);
  f(r.count), f(r.best_gsd_cm), f(r.best_range_m), f(r.first_camera);
  f(r.camera_seen), f(r.camera_unique), f(r.camera_seen_area_m2), f(r.camera_unique_area_m2);
  f(r.camera_seen_area_sum), f(r.camera_unique_area_sum);
  f(r.rays_cast), f(r.footprint_pairs), f(r.cameras_below_surface);
}

}  // namespace

std::vector<std::byte> encode_band(const Target& t, const CoverageResult& r) {
  Writer w;
  w.out.reserve(t.size() * 72 + r.camera_seen.size() * 80 + 256);
  w.put(kMagic);
  each_field(t, r, [&](const auto& v) { w.put(v); });
  return std::move(w.out);
}

void decode_band(const std::vector<std::byte>& bytes, Target& t, CoverageResult& r) {
  Reader in(bytes);
  std::uint64_t magic = 0;
  in.get(magic);
  if (magic != kMagic) Reader::fail();
  t = Target{};
  r = CoverageResult{};
  each_field(t, r, [&](auto& v) { in.get(v); });
  // Consistent sizes, so that the reduction cannot index past an array.
  const std::size_t cells = static_cast<std::size_t>(t.nx) * static_cast<std::size_t>(std::max(t.ny, 0));
  const std::size_t n = t.x.size();
  const bool ok = in.done() && t.nx >= 0 && t.ny >= 0 && t.cell_state.size() == cells && t.cell_sample.size() == cells &&
                  t.y.size() == n && t.z.size() == n && t.nx_.size() == n && t.ny_.size() == n && t.nz_.size() == n &&
                  t.area_m2.size() == n && t.cell.size() == n && (r.count.empty() || r.count.size() == n) &&
                  r.best_gsd_cm.size() == r.count.size() && r.camera_unique.size() == r.camera_seen.size();
  if (!ok) Reader::fail();
  for (const std::int32_t s : t.cell_sample)
    if (s >= static_cast<std::int64_t>(n) || (s >= 0 && r.count.size() != n)) Reader::fail();
}

}  // namespace vantage::coverage
