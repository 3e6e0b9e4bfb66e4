// detail::publication_order against a brute force: every instance keeps its own order,
// and among the instances' next samples the earliest source stamp goes first.
#include "cooperrisk/bus/detail/publication_order.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <random>
#include <vector>

namespace cooperrisk::bus::detail {
namespace {

struct Sample {
  int instance;
  std::int64_t stamp;
};

std::vector<std::size_t> order_of(const std::vector<Sample>& batch) {
  std::vector<std::size_t> order;
  publication_order(
      batch.size(), [&](std::size_t i) { return batch[i].instance; },
      [&](std::size_t i) { return batch[i].stamp; }, order);
  return order;
}

TEST(PublicationOrder, InstanceRunsAreMergedByStamp) {
  // As a cache returns them: B's three, then A's three, then C's two.
  const std::vector<Sample> batch = {{2, 10}, {2, 50}, {2, 80}, {1, 20}, {1, 40},
                                     {1, 70}, {3, 30}, {3, 60}};
  // Publication order: B10 A20 C30 A40 B50 C60 A70 B80.
  EXPECT_EQ(order_of(batch), (std::vector<std::size_t>{0, 3, 6, 4, 1, 7, 5, 2}));
}

TEST(PublicationOrder, AnInstanceKeepsItsOrderWhenItsStampsStepBack) {
  // A's writer clock steps back between its two samples: A still delivers 0 before 1.
  const std::vector<Sample> batch = {{1, 100}, {1, 5}, {2, 50}};
  EXPECT_EQ(order_of(batch), (std::vector<std::size_t>{2, 0, 1}));
  EXPECT_TRUE(order_of({}).empty());
  EXPECT_EQ(order_of({{7, 3}}), std::vector<std::size_t>{0});
  // Equal stamps: the earlier run first.
  EXPECT_EQ(order_of({{1, 5}, {2, 5}}), (std::vector<std::size_t>{0, 1}));
}

TEST(PublicationOrder, MatchesAStableSortForMonotonicStampsOnRandomBatches) {
  // With every instance's stamps increasing (one clock), publication order is the
  // batch stable-sorted by stamp: the brute-force oracle.
  std::mt19937 rng(42);
  for (int trial = 0; trial < 200; ++trial) {
    const int instances = 1 + static_cast<int>(rng() % 5);
    std::vector<std::vector<std::int64_t>> stamps(instances);
    const int n = static_cast<int>(rng() % 20);
    for (int k = 0; k < n; ++k) {
      stamps[rng() % instances].push_back(static_cast<std::int64_t>(rng() % 1000) * 1000 + k);
    }
    std::vector<Sample> batch;
    for (int i = 0; i < instances; ++i) {
      std::sort(stamps[i].begin(), stamps[i].end());
      for (const std::int64_t s : stamps[i]) batch.push_back({i, s});
    }
    std::vector<std::size_t> expected(batch.size());
    for (std::size_t i = 0; i < expected.size(); ++i) expected[i] = i;
    std::stable_sort(expected.begin(), expected.end(),
                     [&](std::size_t a, std::size_t b) { return batch[a].stamp < batch[b].stamp; });
    ASSERT_EQ(order_of(batch), expected) << "trial " << trial;
  }
}

}  // namespace
}  // namespace cooperrisk::bus::detail
