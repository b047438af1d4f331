// ExactSum's fixed-point rounding without library calls against its definition,
// nearbyint(ldexp(x, 40)) as a 128-bit integer: the same raw value for every kind of term
// (ties at 2⁻⁴¹, negatives, floats, terms beyond 2²² where the int64 path ends, the largest
// range), so sums did not change when the fast path came in.
#include "vantage/core/exact_sum.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <vector>

#include "vantage/core/rng.hpp"

using vantage::ExactSum;

namespace {
ExactSum::Int reference(double x) { return static_cast<ExactSum::Int>(std::nearbyint(std::ldexp(x, ExactSum::kFractionBits))); }

ExactSum one(double x) {
  ExactSum s;
  s.add(x);
  return s;
}
}  // namespace

TEST(ExactSum, EachTermRoundsAsNearbyintOfLdexp) {
  vantage::Rng rng(7);
  std::vector<double> terms = {0.0, -0.0, 1.0, -1.0, 0x1p-41, -0x1p-41, 3 * 0x1p-41, -3 * 0x1p-41, 0x1p-42, 5 * 0x1p-42,
                               0x1p11 + 0x1p-41, 0x1p22, -0x1p22, 0x1p22 - 0x1p-40, 0x1p23 + 0x1p-29, 0x1p60, -0x1p86,
                               81.0f, 0.1f, 1e-7f, 123456.789};
  for (int k = 0; k < 200000; ++k) {
    // Random magnitudes from 2⁻⁵⁰ to 2⁸⁶, both signs, random low bits; and exact ties.
    const double m = std::ldexp(rng.uniform01() + 0.5, static_cast<int>(rng.uniform(-50, 86)));
    terms.push_back(k % 2 ? m : -m);
    const double tie = (std::floor(rng.uniform(-1e6, 1e6)) + 0.5) * 0x1p-40;
    terms.push_back(tie);
    terms.push_back(static_cast<float>(rng.uniform(-1e4, 1e4)));
  }
  int differ = 0;
  for (double x : terms)
    if (one(x).raw() != reference(x)) ++differ;
  EXPECT_EQ(differ, 0);
  // A sum is the sum of the rounded terms, whatever their order.
  ExactSum fwd, bwd;
  ExactSum::Int ref = 0;
  for (double x : terms)
    if (std::fabs(x) < 0x1p60) fwd.add(x), ref += reference(x);
  for (auto it = terms.rbegin(); it != terms.rend(); ++it)
    if (std::fabs(*it) < 0x1p60) bwd.add(*it);
  EXPECT_TRUE(fwd.raw() == ref);
  EXPECT_TRUE(fwd == bwd);
}

TEST(ExactSum, NonFiniteTermsMakeTheValueNaN) {
  ExactSum s;
  s.add(1.5);
  EXPECT_EQ(s.value(), 1.5);
  s.add(INFINITY);
  s.add(NAN);
  EXPECT_EQ(s.non_finite(), 2u);
  EXPECT_TRUE(std::isnan(s.value()));
}
