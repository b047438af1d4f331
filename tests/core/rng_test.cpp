#include "vantage/core/rng.hpp"

#include <gtest/gtest.h>

#include <cstdint>
#include <set>

using vantage::MtRng;
using vantage::Rng;

TEST(Rng, ReproducesSplitMix64ReferenceOutputs) {
  // The first outputs of Vigna's reference splitmix64.c for the seed 1234567.
  Rng rng(1234567);
  EXPECT_EQ(rng.next_u64(), 6457827717110365317ULL);
  EXPECT_EQ(rng.next_u64(), 3203168211198807973ULL);
  EXPECT_EQ(rng.next_u64(), 9817491932198370423ULL);
  EXPECT_EQ(rng.next_u64(), 4593380528125082431ULL);
  EXPECT_EQ(rng.next_u64(), 16408922859458223821ULL);
}

TEST(Rng, MtRngIsTheStandardsMersenneTwister) {
  // [rand.predef]: the 10000th output of a default-constructed mt19937_64 (seed 5489).
  MtRng rng(5489);
  std::uint64_t x = 0;
  for (int k = 0; k < 10000; ++k) x = rng.next_u64();
  EXPECT_EQ(x, 9981545732273789042ULL);
}

TEST(Rng, Uniform01IsTheTop53BitsScaledIntoTheUnitInterval) {
  Rng a(42), b(42);
  for (int k = 0; k < 1000; ++k) {
    const std::uint64_t bits = a.next_u64();
    const double u = b.uniform01();
    EXPECT_EQ(u, static_cast<double>(bits >> 11) / 9007199254740992.0);
    EXPECT_GE(u, 0.0);
    EXPECT_LT(u, 1.0);
  }
}

TEST(Rng, DrawsStayInTheirRangesAndCoverThem) {
  Rng rng(7);
  double lo = 1e9, hi = -1e9;
  std::set<std::size_t> seen;
  for (int k = 0; k < 20000; ++k) {
    const double v = rng.uniform(-2.0, 3.0);
    ASSERT_GE(v, -2.0);
    ASSERT_LT(v, 3.0);
    lo = std::min(lo, v), hi = std::max(hi, v);
    const std::size_t n = rng.below(10);
    ASSERT_LT(n, 10u);
    seen.insert(n);
  }
  EXPECT_LT(lo, -1.99);
  EXPECT_GT(hi, 2.99);
  EXPECT_EQ(seen.size(), 10u);
}

TEST(Rng, ASeedIsOneStreamAndNeighbouringSeedsDiffer) {
  Rng a(1), b(1), c(2);
  int same = 0;
  for (int k = 0; k < 100; ++k) {
    const std::uint64_t x = a.next_u64();
    EXPECT_EQ(x, b.next_u64());
    same += x == c.next_u64() ? 1 : 0;
  }
  EXPECT_EQ(same, 0);
  // mix64 is a bijection with avalanche: consecutive inputs land far apart.
  EXPECT_NE(vantage::mix64(1), vantage::mix64(2));
  EXPECT_GT(__builtin_popcountll(vantage::mix64(1) ^ vantage::mix64(2)), 16);
}
