#pragma once
/// Order-independent sums of areas and lengths: every term is rounded once to a fixed point of
/// 2⁻⁴⁰ (about 1e-12) and added as a 128-bit integer. Integer addition is associative, so a sum
/// does not depend on the order of its terms: the totals of an audit are the same whether its
/// target is traced in one piece, in tiles, on any number of threads or on several MPI ranks.
/// Terms are exact when they are floats of at least 2⁻¹⁷ (7.6e-6) or doubles whose last bit is
/// ≥ 2⁻⁴⁰; range ±2⁸⁷ (1.5e26).
#include <cmath>
#include <cstdint>

namespace vantage {

class ExactSum {
 public:
  __extension__ using Int = __int128;
  static constexpr int kFractionBits = 40;

  ExactSum() = default;
  /// Adds one term. O(1). A non-finite term has no fixed-point value: it is counted apart and
  /// value() is then NaN, never a silently finite total.
  void add(double x) {
    if (!std::isfinite(x)) {
      ++non_finite_;
      return;
    }
    // x·2⁴⁰ is exact (a power of two; |x| < 2⁹⁸³ here, as the range allows). Rounded to the
    // nearest integer, ties to even, as std::nearbyint in the default rounding mode: below 2⁵²
    // by adding and taking away ±2⁵² (the sum's last bit is then the unit: no library call),
    // from 2⁵² on y is an integer already. Then through int64 when it fits (one instruction,
    // not a 128-bit conversion call). Bit-identical to nearbyint(ldexp(x, 40)) (tested); the
    // kernel adds one term per 16-ray packet, where those calls showed in its profile.
    const double y = x * 0x1p40;
    const double m = std::copysign(0x1p52, y);
    const double r = std::fabs(y) < 0x1p52 ? (y + m) - m : y;
    v_ += std::fabs(r) < 0x1p62 ? static_cast<Int>(static_cast<std::int64_t>(r)) : static_cast<Int>(r);
  }
  ExactSum& operator+=(double x) {
    add(x);
    return *this;
  }
  ExactSum& operator+=(const ExactSum& o) {
    v_ += o.v_;
    non_finite_ += o.non_finite_;
    return *this;
  }
  /// The sum, correctly rounded from the fixed point to a double.
  double value() const { return non_finite_ ? NAN : std::ldexp(static_cast<double>(v_), -kFractionBits); }
  /// The fixed-point value (units of 2⁻⁴⁰), for sending between processes.
  Int raw() const { return v_; }
  /// Non-finite terms added (value() is NaN when there is any).
  std::uint64_t non_finite() const { return non_finite_; }
  static ExactSum from_raw(Int raw, std::uint64_t non_finite = 0) {
    ExactSum s;
    s.v_ = raw;
    s.non_finite_ = non_finite;
    return s;
  }
  bool operator==(const ExactSum& o) const { return v_ == o.v_ && non_finite_ == o.non_finite_; }

 private:
  Int v_ = 0;
  std::uint64_t non_finite_ = 0;
};

}  // namespace vantage
