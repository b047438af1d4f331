// Lazy greedy set cover over run-compressed sets.
#include <gtest/gtest.h>

#include <algorithm>

#include "vantage/core/error.hpp"
#include "vantage/core/rng.hpp"
#include "vantage/plan/set_cover.hpp"

using namespace vantage;

namespace {

// The textbook greedy, for comparison: the largest gain, ties to the lowest index.
std::vector<std::uint32_t> plain_greedy(const std::vector<std::vector<std::uint32_t>>& sets, const std::vector<float>& w,
                                        double fraction) {
  std::vector<char> covered(w.size(), 0);
  double total = 0.0, have = 0.0;
  for (float x : w) total += x;
  std::vector<std::uint32_t> chosen;
  while (have + 1e-12 * total < fraction * total) {
    double best = 0.0;
    std::uint32_t arg = 0;
    for (std::uint32_t s = 0; s < sets.size(); ++s) {
      double g = 0.0;
      for (auto e : sets[s]) g += covered[e] ? 0.0 : w[e];
      if (g > best) best = g, arg = s;
    }
    if (best <= 0.0) break;
    for (auto e : sets[arg]) covered[e] = 1;
    have += best;
    chosen.push_back(arg);
  }
  return chosen;
}

}  // namespace

TEST(SetCover, RunsCompressConsecutiveIds) {
  plan::RunSets s;
  const std::uint32_t a[] = {1, 2, 3, 7, 8, 10};
  s.add_set(a, 6);
  s.add_set(nullptr, 0);
  ASSERT_EQ(s.sets(), 2u);
  EXPECT_EQ(s.runs(), 3u);
  EXPECT_EQ(s.elements(), 6u);
  EXPECT_EQ(s.begin(0)[1].begin, 7u);
  EXPECT_EQ(s.begin(0)[1].end, 9u);
  EXPECT_EQ(s.begin(1), s.end(1));
}

TEST(SetCover, LazyGreedyChoosesExactlyWhatPlainGreedyChooses) {
  Rng rng(3);
  for (int round = 0; round < 5; ++round) {
    const std::size_t n = 2000;
    std::vector<float> w(n);
    for (auto& x : w) x = round % 2 ? 1.0f : 0.5f + static_cast<float>(rng.below(100)) / 100.0f;
    std::vector<std::vector<std::uint32_t>> raw(300);
    plan::RunSets sets;
    for (auto& s : raw) {
      const std::uint32_t c = static_cast<std::uint32_t>(rng.below(n)), len = 20 + static_cast<std::uint32_t>(rng.below(120));
      for (std::uint32_t e = c; e < std::min<std::uint32_t>(n, c + len); ++e)
        if (rng.below(5)) s.push_back(e);
      sets.add_set(s.data(), s.size());
    }
    plan::SetCoverParams p;
    p.target_fraction = 0.95;
    const auto r = plan::greedy_set_cover(sets, w, p);
    const auto expect = plain_greedy(raw, w, p.target_fraction);
    if (r.status == plan::SetCoverStatus::kReached) {
      EXPECT_EQ(r.chosen, expect) << "round " << round;
    } else {
      EXPECT_EQ(r.chosen, expect) << "round " << round;
      EXPECT_LT(r.reachable_fraction, 0.95);
    }
    // Lazy evaluation: far fewer gains than sets × choices.
    EXPECT_LT(r.gain_evaluations, sets.sets() * std::max<std::size_t>(1, r.chosen.size()));
  }
}

TEST(SetCover, UnreachableTargetIsAStatusWithWhatWasReached) {
  plan::RunSets sets;
  const std::uint32_t a[] = {0, 1, 2}, b[] = {2, 3};
  sets.add_set(a, 3);
  sets.add_set(b, 2);
  const std::vector<float> w(10, 1.0f);  // elements 4..9 are in no set
  plan::SetCoverParams p;
  p.target_fraction = 0.99;
  const auto r = plan::greedy_set_cover(sets, w, p);
  EXPECT_EQ(r.status, plan::SetCoverStatus::kUnreachable);
  EXPECT_DOUBLE_EQ(r.coverage(), 0.4);
  EXPECT_DOUBLE_EQ(r.reachable_fraction, 0.4);
  EXPECT_EQ(r.chosen.size(), 2u);
  EXPECT_EQ(plan::set_cover_status_name(r.status), "target_unreachable");
}

TEST(SetCover, InitialCoverSeparationAndBudget) {
  plan::RunSets sets;
  const std::uint32_t a[] = {0, 1, 2, 3}, b[] = {0, 1, 2}, c[] = {3, 4};
  sets.add_set(a, 4);
  sets.add_set(b, 3);
  sets.add_set(c, 2);
  const std::vector<float> w(5, 1.0f);
  plan::SetCoverParams p;
  p.target_fraction = 1.0;
  // Elements 0–2 are already covered: only set 2 adds anything new.
  auto r = plan::greedy_set_cover(sets, w, p, {1, 1, 1, 0, 0});
  ASSERT_EQ(r.chosen.size(), 1u);
  EXPECT_EQ(r.chosen[0], 2u);
  EXPECT_DOUBLE_EQ(r.initial_fraction, 0.6);
  // Separation: sets 0 and 2 sit 0.5 m apart, so after 0 only 1 remains and 4 stays uncovered.
  p.min_separation_m = 1.0;
  r = plan::greedy_set_cover(sets, w, p, {}, {Vec3(0, 0, 0), Vec3(5, 0, 0), Vec3(0.5, 0, 0)});
  EXPECT_EQ(r.status, plan::SetCoverStatus::kUnreachable);
  EXPECT_EQ(r.chosen, std::vector<std::uint32_t>{0});
  p.min_separation_m = 0.0;
  p.max_sets = 1;
  r = plan::greedy_set_cover(sets, w, p);
  EXPECT_EQ(r.status, plan::SetCoverStatus::kBudget);
  p.max_sets = 10;
  p.target_fraction = 1.5;
  EXPECT_THROW(plan::greedy_set_cover(sets, w, p), Error);
}
