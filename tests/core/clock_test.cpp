#include "cooperrisk/core/clock.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <cstdint>
#include <thread>
#include <vector>

namespace cooperrisk {
namespace {

TEST(SimClockTest, StartsAtGivenTime) {
  EXPECT_EQ(SimClock().now_ns(), 0);
  EXPECT_EQ(SimClock(1'500'000'000).now_ns(), 1'500'000'000);
  EXPECT_DOUBLE_EQ(SimClock(1'500'000'000).now_s(), 1.5);
}

TEST(SimClockTest, MovesOnlyWhenTold) {
  SimClock clock(100);
  EXPECT_EQ(clock.now_ns(), 100);
  EXPECT_EQ(clock.now_ns(), 100);
  clock.advance_ns(50);
  EXPECT_EQ(clock.now_ns(), 150);
  clock.advance_s(0.25);
  EXPECT_EQ(clock.now_ns(), 250'000'150);
  clock.set_ns(7);
  EXPECT_EQ(clock.now_ns(), 7);
  clock.set_ns(-3);  // set may go backwards (a scenario restart)
  EXPECT_EQ(clock.now_ns(), -3);
  clock.advance_ns(-2);
  EXPECT_EQ(clock.now_ns(), -5);
}

TEST(SimClockTest, UsableThroughClockInterface) {
  SimClock sim(2'000'000'000);
  const Clock& clock = sim;
  EXPECT_DOUBLE_EQ(clock.now_s(), 2.0);
  sim.advance_s(0.5);
  EXPECT_EQ(clock.now_ns(), 2'500'000'000);
}

TEST(SimClockTest, ConcurrentAdvancesAreNotLost) {
  SimClock clock;
  constexpr int kThreads = 4;
  constexpr int kSteps = 10'000;
  std::vector<std::thread> threads;
  threads.reserve(kThreads);
  for (int t = 0; t < kThreads; ++t) {
    threads.emplace_back([&clock] {
      for (int i = 0; i < kSteps; ++i) {
        clock.advance_ns(3);
      }
    });
  }
  for (auto& thread : threads) {
    thread.join();
  }
  EXPECT_EQ(clock.now_ns(), std::int64_t{3} * kThreads * kSteps);
}

TEST(SystemClockTest, FollowsWallTime) {
  const SystemClock clock;
  const auto wall = std::chrono::duration_cast<std::chrono::nanoseconds>(
                        std::chrono::system_clock::now().time_since_epoch())
                        .count();
  const std::int64_t now = clock.now_ns();
  EXPECT_LT(std::abs(now - wall), std::int64_t{1'000'000'000});
  EXPECT_GT(clock.now_s(), 1.6e9);  // after 2020
  EXPECT_LT(std::abs(SystemClock::wall_now_ns() - now), std::int64_t{1'000'000'000});
}

}  // namespace
}  // namespace cooperrisk
