#include <gtest/gtest.h>

#include <string>
#include <thread>
#include <vector>

#include "../../src/scene/device_errors.hpp"

using vantage::scene::detail::DeviceErrors;

TEST(DeviceErrors, DescribeCarriesTheLastMessageOnce) {
  DeviceErrors e;
  EXPECT_EQ(e.describe("scene build failed"), "Embree: scene build failed (no message from Embree)");
  e.record("invalid argument: first");
  e.record("out of memory: second");
  EXPECT_EQ(e.describe("scene build failed"), "Embree: scene build failed (out of memory: second)");
  // Consumed: a later failure does not repeat an old message.
  EXPECT_EQ(e.describe("scene build failed"), "Embree: scene build failed (no message from Embree)");
}

TEST(DeviceErrors, RecordsFromManyThreadsKeepOneWholeMessage) {
  // Embree reports from its build threads: concurrent records must leave one intact message.
  DeviceErrors e;
  std::vector<std::thread> threads;
  for (int t = 0; t < 4; ++t)
    threads.emplace_back([&e, t] {
      for (int k = 0; k < 2000; ++k) e.record("thread " + std::to_string(t) + std::string(40, 'x'));
    });
  for (auto& th : threads) th.join();
  const std::string d = e.describe("build");
  ASSERT_EQ(d.size(), std::string("Embree: build (thread 0").size() + 40 + 1) << d;
  EXPECT_EQ(d.rfind("Embree: build (thread ", 0), 0u) << d;
  EXPECT_EQ(d.substr(d.size() - 41), std::string(40, 'x') + ")") << d;
}
