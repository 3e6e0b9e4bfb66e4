#pragma once
// Optimal rectangular linear assignment: given an n x m cost matrix, pick pairs
// (row, column), each row and each column at most once, never a forbidden pair, so
// that
//   1. as many pairs as possible are made (maximum cardinality over allowed pairs),
//   2. among those, the total cost is minimal.
// A pair is forbidden when its cost is +inf or NaN, or above `max_cost`. Without
// forbidden pairs this is the classic problem: min(n, m) pairs of minimum total cost.
//
// Why maximum cardinality first: a tracker gates pairs (forbidden = outside the gate)
// and then wants every detection that can be explained by a track to be explained;
// the EPA metric (REFERENCE.md section 4) matches predicted to ground-truth agents
// with pairs beyond 2 m rejected. Both are the usual "forbidden = very large cost"
// formulation, done here without a magic constant: forbidden pairs get a penalty
// computed from the finite costs that is larger than any possible saving, so the
// optimum never trades a pair for a cheaper total.
//
// Algorithm: the allowed pairs are split into connected components (independent
// problems; a gated tracker's are mostly 1 x 1), each solved by shortest augmenting
// paths with dual potentials (the Hungarian method in its Jonker-Volgenant / Dijkstra
// form), O(k^2 K) for k = min(n, m), K = max(n, m). About 0.3 ms for a dense 100 x 100
// (BM_Assignment100Dense in tests/bench/tracking_bench.cpp; README).
// Threading: a pure function, safe from any thread.

#include <cstddef>
#include <limits>
#include <span>
#include <vector>

namespace cooperrisk::assignment {

/// A cost that marks a pair as forbidden.
inline constexpr double kForbidden = std::numeric_limits<double>::infinity();

/// The optimal assignment.
struct Assignment {
  /// row_to_col[r] = the column assigned to row r, or -1 (unassigned). Size n.
  std::vector<int> row_to_col;
  /// col_to_row[c] = the row assigned to column c, or -1. Size m.
  std::vector<int> col_to_row;
  /// Sum of the costs of the assigned pairs (forbidden pairs are never assigned).
  double total_cost = 0.0;
  /// Number of assigned pairs.
  std::size_t pairs = 0;
};

/// Solves the assignment for the row-major `costs` of `rows` x `cols` (costs[r * cols
/// + c] is the cost of row r with column c; any finite value, negative included).
/// Pairs with a cost above `max_cost`, +inf or NaN are forbidden. An empty matrix
/// (rows or cols = 0) gives an empty assignment. Throws std::invalid_argument when
/// costs.size() != rows * cols or rows, cols exceed INT_MAX (a programming error).
[[nodiscard]] Assignment solve(std::span<const double> costs, std::size_t rows, std::size_t cols,
                               double max_cost = kForbidden);

}  // namespace cooperrisk::assignment
