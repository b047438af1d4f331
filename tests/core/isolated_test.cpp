#include "vantage/core/isolated.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <csignal>
#include <limits>
#include <string>
#include <thread>
#include <vector>

#include "vantage/core/budget.hpp"
#include "vantage/core/error.hpp"

using namespace vantage;

namespace {
std::string failure(const std::function<std::string()>& work, const IsolationLimits& limits = {}) {
  try {
    run_isolated(work, "in.dat", "the reader", limits);
  } catch (const Error& e) {
    EXPECT_EQ(e.exit_code(), 2);
    EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos) << e.what();
    return e.what();
  }
  return "no error";
}
}  // namespace

TEST(Isolated, ResultComesBackByteForByte) {
  std::string big(3 << 20, '\0');
  for (std::size_t i = 0; i < big.size(); ++i) big[i] = static_cast<char>(i * 7 + 3);
  EXPECT_EQ(run_isolated([&] { return big; }, "in.dat", "the reader"), big);
}

TEST(Isolated, ErrorKeepsCategoryAndMessage) {
  try {
    run_isolated([]() -> std::string { throw_input_error("in.dat", 7, "bad value"); }, "in.dat", "the reader");
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.category(), ErrorCategory::kInput);
    EXPECT_EQ(e.line(), 7);
    EXPECT_STREQ(e.what(), "in.dat:7: bad value");
  }
}

TEST(Isolated, CrashBecomesOneLine) {
  const auto m = failure([]() -> std::string {
    std::raise(SIGSEGV);
    return {};
  });
#if defined(__SANITIZE_ADDRESS__)
  // AddressSanitizer catches the signal itself and exits 1: still a crash line.
  EXPECT_NE(m.find("in.dat: the reader crashed on it ("), std::string::npos) << m;
#else
  EXPECT_NE(m.find("in.dat: the reader crashed on it (SIGSEGV)"), std::string::npos) << m;
#endif
}

TEST(Isolated, EndlessLoopIsStoppedAtTheTimeLimit) {
  const auto t0 = std::chrono::steady_clock::now();
  const auto m = failure(
      []() -> std::string {
        for (;;) std::this_thread::sleep_for(std::chrono::milliseconds(10));
      },
      {0, 0.3});
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_NE(m.find("did not finish reading it within 1 s"), std::string::npos) << m;
  EXPECT_GE(s, 0.3);
  EXPECT_LT(s, 2.0);
}

#if !defined(__SANITIZE_ADDRESS__)
TEST(Isolated, RunawayAllocationStopsAtTheMemoryLimit) {
  // 64 MB more than the child inherits: a vector grown without bound hits it after a few doublings.
  const auto m = failure(
      []() -> std::string {
        std::vector<std::vector<char>> hog;
        for (;;) hog.emplace_back(std::size_t(8) << 20, 'x');
      },
      {std::size_t(64) << 20, 10.0});
  EXPECT_NE(m.find("in.dat: reading it needs more than 64 MB of memory"), std::string::npos) << m;
}
#endif

TEST(Isolated, ExcerptIsPrintableAndCut) {
  EXPECT_EQ(printable_excerpt("a\x01\nb\x1b[2J\x7f 5°", 80), "a??b?[2J? 5°");
  EXPECT_EQ(printable_excerpt(std::string(200, 'x'), 80), std::string(80, 'x') + "…");
}

TEST(Budget, SizesParseAndPrint) {
  EXPECT_EQ(parse_size("500M", "--max-memory"), std::size_t(500) << 20);
  EXPECT_EQ(parse_size("4G", "--max-memory"), std::size_t(4) << 30);
  EXPECT_EQ(parse_size("1.5G", "--max-memory"), std::size_t(3) << 29);
  EXPECT_EQ(parse_size("2GB", "--max-memory"), std::size_t(2) << 30);
  for (const char* bad : {"", "-1G", "lots", "4X", "1e300G", "100K"}) {
    try {
      parse_size(bad, "--max-memory");
      ADD_FAILURE() << bad;
    } catch (const Error& e) {
      EXPECT_EQ(e.exit_code(), 1);
      EXPECT_NE(std::string(e.what()).find("--max-memory"), std::string::npos);
    }
  }
  EXPECT_EQ(size_text(512.0 * 1024 * 1024), "512 MB");
  EXPECT_EQ(size_text(4.2 * 1024 * 1024 * 1024), "4.2 GB");
  EXPECT_EQ(size_text(1e300), "more than 10 EB");
}

TEST(Budget, CheckMemoryRefusesWhatTheBudgetCannotHold) {
  const Budget budget(0.0, 0.0, std::size_t(512) << 20);
  EXPECT_TRUE(budget.memory_given());
  EXPECT_EQ(budget.memory_bytes(), std::size_t(512) << 20);
  EXPECT_NO_THROW(budget.check_memory(1e6, "a small array"));
  try {
    budget.check_memory(4.0 * (1 << 30), "the DEM's 1000000000 cells");
    ADD_FAILURE();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("the DEM's 1000000000 cells needs 4.0 GB of memory"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("`max_memory` is 512 MB"), std::string::npos) << e.what();
  }
  EXPECT_THROW(budget.check_memory(std::numeric_limits<double>::infinity(), "x"), Error);
  // Without a limit given: the default share of RAM, for the unlimited budget too.
  for (const Budget& b : {Budget(), Budget(5.0)}) {
    EXPECT_FALSE(b.memory_given());
    EXPECT_NEAR(double(b.memory_bytes()), kDefaultMemoryShare * double(physical_memory_bytes()), 4096.0);
    EXPECT_NO_THROW(b.check_memory(1e6, "a small array"));
    EXPECT_THROW(b.check_memory(4.0 * double(physical_memory_bytes()), "four times the RAM"), Error);
  }
}

TEST(Budget, TwoCallsHoldTwoMemoryLimits) {
  // The memory limit is the call's, not the process's: a tight budget refuses what another
  // call's default budget accepts at the same time.
  const Budget tight(0.0, 0.0, std::size_t(64) << 20), loose;
  EXPECT_THROW(tight.check_memory(double(std::size_t(1) << 30), "a 1 GB raster"), Error);
  if (physical_memory_bytes() >= (std::size_t(4) << 30)) {  // 1 GB is within the default 3/4 of 4 GB
    EXPECT_NO_THROW(loose.check_memory(double(std::size_t(1) << 30), "a 1 GB raster"));
  }
  EXPECT_EQ(Budget(tight).memory_bytes(), std::size_t(64) << 20) << "copies share the limit";
}

TEST(Budget, TimeBudget) {
  EXPECT_FALSE(Budget().spent());
  const Budget b(0.05);
  EXPECT_GT(b.seconds_left(), 0.0);
  EXPECT_FALSE(b.spent());
  std::this_thread::sleep_for(std::chrono::milliseconds(60));
  EXPECT_TRUE(b.spent());
  EXPECT_FALSE(Budget(0).spent());
}

// Work without a best-so-far result gives up at the budget; once a best-so-far loop has stopped
// at it, the rest of the run has one more budget to finish that result, then gives up too.
TEST(Budget, CheckThrowsPastTheDeadline) {
  {
    const Budget b(0.05);
    EXPECT_NO_THROW(b.check("the test"));
    std::this_thread::sleep_for(std::chrono::milliseconds(60));
    try {
      b.check("the test kernel");
      ADD_FAILURE() << "no throw past the deadline";
    } catch (const Error& e) {
      EXPECT_EQ(e.category(), ErrorCategory::kInput);
      EXPECT_EQ(e.exit_code(), 2);
      EXPECT_NE(std::string(e.what()).find("stopped at `max_seconds` 0.05: the test kernel did not finish"), std::string::npos)
          << e.what();
    }
    EXPECT_FALSE(b.stopped());
  }
  {
    // A best-so-far loop notices the budget: the deadline for finishing moves to 2x the budget.
    const Budget b(0.05);
    const Budget copy = b;  // copies share the state
    std::this_thread::sleep_for(std::chrono::milliseconds(60));
    EXPECT_TRUE(copy.spent());
    EXPECT_TRUE(b.stopped());
    EXPECT_EQ(b.stops(), 1u);
    EXPECT_NO_THROW(b.check("finishing"));
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    EXPECT_THROW(b.check("finishing"), Error);
  }
  {
    // Finishing time granted up front (optimize): a probe straddling the budget still completes.
    const Budget b(0.05, 0.1);
    std::this_thread::sleep_for(std::chrono::milliseconds(60));
    EXPECT_NO_THROW(b.check("a probe"));
  }
  const Budget none;
  EXPECT_NO_THROW(none.check("no budget"));
  none.cancel();  // the unlimited budget cannot be cancelled
  EXPECT_FALSE(none.spent());
  EXPECT_FALSE(none.stopped());
}

// A cancel from any copy stops every holder at its next check, with no deadline at all.
TEST(Budget, CancelStopsEveryCopy) {
  const Budget b = Budget::cancellable();
  const Budget held = b;
  EXPECT_FALSE(held.spent());
  EXPECT_NO_THROW(held.check("before"));
  EXPECT_EQ(held.seconds_left(), std::numeric_limits<double>::infinity());
  std::thread([b] { b.cancel(); }).join();
  EXPECT_TRUE(held.cancelled());
  EXPECT_TRUE(held.spent());
  EXPECT_EQ(held.seconds_left(), 0.0);
  try {
    held.check("the kernel");
    ADD_FAILURE() << "no throw after cancel";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("cancelled: the kernel did not finish"), std::string::npos) << e.what();
  }
  // Another budget is untouched.
  EXPECT_FALSE(Budget(100.0).spent());
}
