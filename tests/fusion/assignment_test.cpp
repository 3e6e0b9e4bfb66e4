// cooperrisk_assignment against hand-solved cases and a brute-force oracle that tries
// every partial one-to-one assignment of small random matrices (square, wide, tall,
// with forbidden entries, a gate and negative costs).
#include "cooperrisk/assignment/assignment.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <stdexcept>
#include <vector>

namespace cooperrisk::assignment {
namespace {

constexpr double kInf = kForbidden;

// The best (most pairs, then least cost) of all partial assignments using allowed
// pairs only, by recursion over the rows: each row takes a free allowed column or none.
struct Best {
  std::size_t pairs = 0;
  double cost = 0.0;
};

void brute_force(const std::vector<double>& costs, std::size_t rows, std::size_t cols,
                 double max_cost, std::size_t row, std::vector<char>& used, std::size_t pairs,
                 double cost, Best& best) {
  if (row == rows) {
    if (pairs > best.pairs || (pairs == best.pairs && cost < best.cost)) best = {pairs, cost};
    return;
  }
  brute_force(costs, rows, cols, max_cost, row + 1, used, pairs, cost, best);
  for (std::size_t c = 0; c < cols; ++c) {
    const double x = costs[row * cols + c];
    if (used[c] != 0 || !(x <= max_cost) || std::isinf(x)) continue;
    used[c] = 1;
    brute_force(costs, rows, cols, max_cost, row + 1, used, pairs + 1, cost + x, best);
    used[c] = 0;
  }
}

Best oracle(const std::vector<double>& costs, std::size_t rows, std::size_t cols,
            double max_cost = kInf) {
  std::vector<char> used(cols, 0);
  Best best;
  brute_force(costs, rows, cols, max_cost, 0, used, 0, 0.0, best);
  return best;
}

// The returned assignment is one-to-one, uses allowed pairs only and its bookkeeping
// (pairs, total cost, both directions) is consistent.
void expect_consistent(const Assignment& a, const std::vector<double>& costs, std::size_t rows,
                       std::size_t cols, double max_cost) {
  ASSERT_EQ(a.row_to_col.size(), rows);
  ASSERT_EQ(a.col_to_row.size(), cols);
  std::size_t pairs = 0;
  double total = 0.0;
  for (std::size_t r = 0; r < rows; ++r) {
    const int c = a.row_to_col[r];
    if (c < 0) continue;
    ASSERT_LT(static_cast<std::size_t>(c), cols);
    EXPECT_EQ(a.col_to_row[static_cast<std::size_t>(c)], static_cast<int>(r));
    const double x = costs[r * cols + static_cast<std::size_t>(c)];
    EXPECT_TRUE(x <= max_cost && !std::isinf(x)) << "forbidden pair " << r << "," << c;
    total += x;
    ++pairs;
  }
  for (std::size_t c = 0; c < cols; ++c) {
    const int r = a.col_to_row[c];
    if (r >= 0) {
      EXPECT_EQ(a.row_to_col[static_cast<std::size_t>(r)], static_cast<int>(c));
    }
  }
  EXPECT_EQ(a.pairs, pairs);
  EXPECT_NEAR(a.total_cost, total, 1e-9);
}

TEST(AssignmentTest, HandSquareCase) {
  // [4 1 3; 2 0 5; 3 2 2]: of the six permutations, 0->1, 1->0, 2->2 (1 + 2 + 2) is the
  // only one at 5; row 1's cheapest column (1, cost 0) is not part of it.
  const std::vector<double> c{4, 1, 3, 2, 0, 5, 3, 2, 2};
  const Assignment a = solve(c, 3, 3);
  EXPECT_EQ(a.row_to_col, (std::vector<int>{1, 0, 2}));
  EXPECT_DOUBLE_EQ(a.total_cost, 5.0);
  EXPECT_EQ(a.pairs, 3U);
}

TEST(AssignmentTest, GreedyIsNotOptimal) {
  // Row 0's cheapest column is also row 1's only good one.
  const std::vector<double> c{1, 2, 1, 100};
  const Assignment a = solve(c, 2, 2);
  EXPECT_EQ(a.row_to_col, (std::vector<int>{1, 0}));
  EXPECT_DOUBLE_EQ(a.total_cost, 3.0);
}

TEST(AssignmentTest, WideAndTallMatrices) {
  const std::vector<double> wide{5, 1, 9, 2, 8, 1};  // 2 x 3
  const Assignment w = solve(wide, 2, 3);
  EXPECT_EQ(w.row_to_col, (std::vector<int>{1, 2}));
  EXPECT_EQ(w.col_to_row, (std::vector<int>{-1, 0, 1}));
  EXPECT_DOUBLE_EQ(w.total_cost, 2.0);
  const std::vector<double> tall{5, 2, 1, 8, 9, 1};  // 3 x 2
  const Assignment t = solve(tall, 3, 2);
  EXPECT_EQ(t.row_to_col, (std::vector<int>{-1, 0, 1}));
  EXPECT_DOUBLE_EQ(t.total_cost, 2.0);
}

TEST(AssignmentTest, ForbiddenPairsAreNeverAssigned) {
  // Row 1 can only take column 0; the optimum gives it column 0 even though row 0
  // would be cheaper there, because one more pair beats any saving.
  const std::vector<double> c{1, 50, 10, kInf};
  const Assignment a = solve(c, 2, 2);
  EXPECT_EQ(a.row_to_col, (std::vector<int>{1, 0}));
  EXPECT_EQ(a.pairs, 2U);
  EXPECT_DOUBLE_EQ(a.total_cost, 60.0);
}

TEST(AssignmentTest, GateForbidsExpensivePairs) {
  const std::vector<double> c{1, 50, 10, 3};
  const Assignment a = solve(c, 2, 2, 5.0);
  EXPECT_EQ(a.row_to_col, (std::vector<int>{0, 1}));
  const Assignment g = solve(c, 2, 2, 2.0);
  EXPECT_EQ(g.row_to_col, (std::vector<int>{0, -1}));
  EXPECT_EQ(g.pairs, 1U);
}

TEST(AssignmentTest, NanIsForbiddenAndAllForbiddenGivesNothing) {
  const double nan = std::nan("");
  const std::vector<double> c{nan, 2, kInf, nan};
  const Assignment a = solve(c, 2, 2);
  EXPECT_EQ(a.row_to_col, (std::vector<int>{1, -1}));
  const std::vector<double> none{kInf, nan, kInf, kInf};
  const Assignment n = solve(none, 2, 2);
  EXPECT_EQ(n.row_to_col, (std::vector<int>{-1, -1}));
  EXPECT_EQ(n.pairs, 0U);
}

TEST(AssignmentTest, EmptyMatrices) {
  EXPECT_TRUE(solve({}, 0, 0).row_to_col.empty());
  const Assignment r = solve({}, 3, 0);
  EXPECT_EQ(r.row_to_col, (std::vector<int>{-1, -1, -1}));
  EXPECT_TRUE(r.col_to_row.empty());
  EXPECT_EQ(solve({}, 0, 2).col_to_row, (std::vector<int>{-1, -1}));
}

TEST(AssignmentTest, SizeMismatchThrows) {
  const std::vector<double> c{1, 2, 3};
  EXPECT_THROW((void)solve(c, 2, 2), std::invalid_argument);
}

TEST(AssignmentTest, MatchesBruteForceOnRandomMatrices) {
  std::mt19937_64 rng(20240601);
  std::uniform_int_distribution<std::size_t> size(1, 6);
  std::uniform_real_distribution<double> cost(-5.0, 20.0);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (int trial = 0; trial < 3000; ++trial) {
    const std::size_t rows = size(rng);
    const std::size_t cols = size(rng);
    const double forbidden_share = (trial % 3) * 0.3;  // 0, 0.3, 0.6
    const bool integer = trial % 2 == 0;               // many ties
    std::vector<double> c(rows * cols);
    for (double& x : c) {
      x = unit(rng) < forbidden_share ? kInf : cost(rng);
      if (integer && !std::isinf(x)) x = std::round(x);
    }
    const double gate = trial % 5 == 0 ? 10.0 : kInf;
    const Assignment a = solve(c, rows, cols, gate);
    const Best b = oracle(c, rows, cols, gate);
    SCOPED_TRACE(::testing::Message() << "trial " << trial << " " << rows << "x" << cols);
    expect_consistent(a, c, rows, cols, gate);
    EXPECT_EQ(a.pairs, b.pairs);
    EXPECT_NEAR(a.total_cost, b.cost, 1e-9);
  }
}

TEST(AssignmentTest, WideRangeOfCostsKeepsMaximumCardinality) {
  // A forbidden-pair penalty that is a fixed constant (say 1e6) would trade the pair
  // for the saving here; the derived penalty does not.
  const std::vector<double> c{1e-3, 1e7, 5e6, kInf};
  const Assignment a = solve(c, 2, 2);
  EXPECT_EQ(a.pairs, 2U);
  EXPECT_EQ(a.row_to_col, (std::vector<int>{1, 0}));
}

TEST(AssignmentTest, LargeRandomMatrixIsOneToOneAndBeatsGreedy) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> cost(0.0, 1.0);
  const std::size_t n = 100;
  std::vector<double> c(n * n);
  for (double& x : c) x = cost(rng);
  const Assignment a = solve(c, n, n);
  expect_consistent(a, c, n, n, kInf);
  EXPECT_EQ(a.pairs, n);
  // Greedy row by row as a loose upper bound.
  std::vector<char> used(n, 0);
  double greedy = 0.0;
  for (std::size_t r = 0; r < n; ++r) {
    std::size_t best = n;
    for (std::size_t col = 0; col < n; ++col) {
      if (used[col] == 0 && (best == n || c[r * n + col] < c[r * n + best])) best = col;
    }
    used[best] = 1;
    greedy += c[r * n + best];
  }
  EXPECT_LT(a.total_cost, greedy);
  // Random 100x100 uniform costs: the optimum is close to zeta(2) = 1.645 (Aldous).
  EXPECT_LT(a.total_cost, 2.5);
}

}  // namespace
}  // namespace cooperrisk::assignment
