#pragma once
/// The project's seeded random numbers. Every random choice of the library (procedural scenes,
/// lattice trials, the optimizer's probes) draws from here, so that a seed means the same result
/// with any standard library, compiler and thread count: std::uniform_*_distribution is
/// implementation-defined and is not used.
///
/// Rng is SplitMix64 (Steele, Lea & Flood, "Fast splittable pseudorandom number generators",
/// OOPSLA 2014): a 64-bit state advanced by the golden-ratio increment 0x9E3779B97F4A7C15 and
/// passed through the mix64 finaliser. Period 2^64; every 64-bit output appears once per period.
/// Not cryptographic. Cheap to create, so one Rng per stream (per waypoint, per scene part) is
/// the intended use; an Rng is not thread-safe, separate objects are independent.
#include <cstddef>
#include <cstdint>
#include <random>

namespace vantage {

/// SplitMix64's finaliser: a 64-bit bijection with full avalanche. Also a good hash of a
/// counter or of a combination of seeds. Pure, O(1).
constexpr std::uint64_t mix64(std::uint64_t z) {
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

/// The draws every generator below offers, on top of a 64-bit engine `E` (a callable returning
/// std::uint64_t, constructible from a std::uint64_t seed).
template <class E>
class BasicRng {
 public:
  /// The same seed gives the same stream on every platform.
  explicit BasicRng(std::uint64_t seed) : engine_(seed) {}

  /// The next 64 raw bits.
  std::uint64_t next_u64() { return engine_(); }
  /// Uniform in [0, 1) from the top 53 bits: every value is exact in double, 1 is never returned.
  double uniform01() { return static_cast<double>(next_u64() >> 11) * 0x1.0p-53; }
  /// Uniform in [lo, hi) (lo + (hi − lo)·uniform01()).
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform01(); }
  /// Uniform in [0, n) by modulo, n > 0: the bias is n / 2^64, below 2^-40 for n < 2^24.
  std::size_t below(std::size_t n) { return static_cast<std::size_t>(next_u64() % n); }

 private:
  E engine_;
};

/// SplitMix64's state and step (see the file comment). Use it through Rng.
class SplitMix64 {
 public:
  /// The seed is the initial state; every value is a valid seed (0 too).
  explicit SplitMix64(std::uint64_t seed) : state_(seed) {}
  /// Advances the state and returns mix64 of it. O(1).
  std::uint64_t operator()() {
    state_ += 0x9E3779B97F4A7C15ULL;  // the golden-ratio increment
    return mix64(state_);
  }

 private:
  std::uint64_t state_;
};

/// The project's random number generator: SplitMix64 with the draws of BasicRng.
using Rng = BasicRng<SplitMix64>;

/// The 64-bit Mersenne Twister (std::mt19937_64, whose output the standard fixes exactly; period
/// 2^19937 − 1) with the same draws. Only for the lattice search (plan/lattice), whose seeded
/// trials were drawn from it before Rng existed: switching would change the plan a seed gives.
/// New code uses Rng.
using MtRng = BasicRng<std::mt19937_64>;

}  // namespace vantage
