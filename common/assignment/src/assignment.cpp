#include "cooperrisk/assignment/assignment.hpp"

#include <algorithm>
#include <climits>
#include <stdexcept>

namespace cooperrisk::assignment {
namespace {

// NaN fails both comparisons, so it is forbidden too.
bool is_allowed(double cost, double max_cost) { return cost <= max_cost && cost < kForbidden; }

// A complete k x K problem (k <= K) with every entry finite: the input, transposed when
// it has more rows than columns, allowed costs shifted to [0, range] and forbidden ones
// replaced by a penalty above any saving (see make_working).
struct Working {
  std::size_t rows = 0;
  std::size_t cols = 0;
  bool transposed = false;
  bool any_allowed = false;
  std::vector<double> cost;
  std::vector<char> allowed;
};

// With allowed costs in [0, R] any two complete assignments differ by at most k * R in
// their allowed part, so a forbidden pair costing more than k * R above the largest
// allowed cost can never be worth it: the optimum has the fewest forbidden pairs, i.e.
// the most allowed ones, and among those the least cost. The shift by the minimum does
// not change which assignment of a given cardinality is cheapest.
Working make_working(std::span<const double> costs, std::size_t rows, std::size_t cols,
                     double max_cost) {
  Working w;
  w.transposed = rows > cols;
  w.rows = w.transposed ? cols : rows;
  w.cols = w.transposed ? rows : cols;
  w.cost.resize(rows * cols);
  w.allowed.resize(rows * cols);
  double lo = kForbidden;
  double hi = -kForbidden;
  for (std::size_t r = 0; r < rows; ++r) {
    for (std::size_t c = 0; c < cols; ++c) {
      const double x = costs[r * cols + c];
      const std::size_t at = w.transposed ? c * w.cols + r : r * w.cols + c;
      w.allowed[at] = static_cast<char>(is_allowed(x, max_cost));
      w.cost[at] = x;
      if (w.allowed[at] != 0) {
        lo = std::min(lo, x);
        hi = std::max(hi, x);
      }
    }
  }
  w.any_allowed = lo <= hi;
  if (!w.any_allowed) return w;
  const double range = hi - lo;
  const double penalty = static_cast<double>(w.rows + 1) * range + 1.0;
  for (std::size_t i = 0; i < w.cost.size(); ++i) {
    w.cost[i] = w.allowed[i] != 0 ? w.cost[i] - lo : range + penalty;
  }
  return w;
}

// Shortest augmenting paths with dual potentials u (rows), v (columns). Row r enters
// through a virtual column `cols`; a Dijkstra-like search over reduced costs
// cost - u - v (kept >= 0 by the potential updates) finds the cheapest path to a free
// column, then the path is flipped. Returns the row of every real column (-1 = free).
std::vector<int> shortest_augmenting_paths(const Working& w) {
  const std::size_t n = w.rows;
  const std::size_t m = w.cols;
  const std::size_t virtual_col = m;
  std::vector<double> u(n, 0.0);
  std::vector<double> v(m + 1, 0.0);
  std::vector<int> col_row(m + 1, -1);
  std::vector<std::size_t> prev_col(m, virtual_col);
  std::vector<double> dist(m);
  std::vector<char> done(m + 1);
  for (std::size_t r = 0; r < n; ++r) {
    col_row[virtual_col] = static_cast<int>(r);
    std::fill(dist.begin(), dist.end(), kForbidden);
    std::fill(done.begin(), done.end(), 0);
    std::size_t cur = virtual_col;
    while (true) {
      done[cur] = 1;
      const auto row = static_cast<std::size_t>(col_row[cur]);
      const double* row_cost = &w.cost[row * m];
      double best = kForbidden;
      std::size_t best_col = virtual_col;
      for (std::size_t j = 0; j < m; ++j) {
        if (done[j] != 0) continue;
        const double reduced = row_cost[j] - u[row] - v[j];
        if (reduced < dist[j]) {
          dist[j] = reduced;
          prev_col[j] = cur;
        }
        if (dist[j] < best) {
          best = dist[j];
          best_col = j;
        }
      }
      // Raise the tree's potentials by the step so that the reduced costs stay >= 0
      // and the edge to best_col becomes tight.
      for (std::size_t j = 0; j <= m; ++j) {
        if (done[j] != 0) {
          u[static_cast<std::size_t>(col_row[j])] += best;
          v[j] -= best;
        } else {
          dist[j] -= best;
        }
      }
      cur = best_col;
      if (col_row[cur] < 0) break;
    }
    while (cur != virtual_col) {
      const std::size_t p = prev_col[cur];
      col_row[cur] = col_row[p];
      cur = p;
    }
  }
  col_row.pop_back();
  return col_row;
}

// Union-find over rows (0..n-1) and columns (n..n+m-1) joined by allowed pairs. Pairs
// never cross components, so each component is an independent problem; in a gated
// tracker most are 1 x 1, which turns O(n^3) into nearly O(n m).
class Components {
 public:
  explicit Components(std::size_t size) : parent_(size) {
    for (std::size_t i = 0; i < size; ++i) parent_[i] = i;
  }
  std::size_t find(std::size_t i) {
    while (parent_[i] != i) {
      parent_[i] = parent_[parent_[i]];
      i = parent_[i];
    }
    return i;
  }
  void join(std::size_t a, std::size_t b) { parent_[find(a)] = find(b); }

 private:
  std::vector<std::size_t> parent_;
};

// Solves the sub-problem on `rows` x `cols` (indices into the full matrix) into `out`.
void solve_component(std::span<const double> costs, std::size_t cols_total, double max_cost,
                     const std::vector<std::size_t>& rows, const std::vector<std::size_t>& cols,
                     Assignment& out) {
  std::vector<double> sub(rows.size() * cols.size());
  for (std::size_t r = 0; r < rows.size(); ++r) {
    for (std::size_t c = 0; c < cols.size(); ++c) {
      sub[r * cols.size() + c] = costs[rows[r] * cols_total + cols[c]];
    }
  }
  const Working w = make_working(sub, rows.size(), cols.size(), max_cost);
  if (!w.any_allowed) return;
  const std::vector<int> col_row = shortest_augmenting_paths(w);
  for (std::size_t wc = 0; wc < w.cols; ++wc) {
    if (col_row[wc] < 0) continue;
    const auto wr = static_cast<std::size_t>(col_row[wc]);
    if (w.allowed[wr * w.cols + wc] == 0) continue;  // a forbidden pair: left unassigned
    const std::size_t r = rows[w.transposed ? wc : wr];
    const std::size_t c = cols[w.transposed ? wr : wc];
    out.row_to_col[r] = static_cast<int>(c);
    out.col_to_row[c] = static_cast<int>(r);
    out.total_cost += costs[r * cols_total + c];
    ++out.pairs;
  }
}

}  // namespace

Assignment solve(std::span<const double> costs, std::size_t rows, std::size_t cols,
                 double max_cost) {
  if (rows > static_cast<std::size_t>(INT_MAX) || cols > static_cast<std::size_t>(INT_MAX)) {
    throw std::invalid_argument("assignment::solve: rows or cols exceed INT_MAX");
  }
  if (costs.size() != rows * cols) {
    throw std::invalid_argument("assignment::solve: costs.size() != rows * cols");
  }
  Assignment out;
  out.row_to_col.assign(rows, -1);
  out.col_to_row.assign(cols, -1);
  if (rows == 0 || cols == 0) return out;

  Components components(rows + cols);
  for (std::size_t r = 0; r < rows; ++r) {
    for (std::size_t c = 0; c < cols; ++c) {
      if (is_allowed(costs[r * cols + c], max_cost)) components.join(r, rows + c);
    }
  }
  // Members of each component in index order, keyed by the component's root.
  std::vector<std::vector<std::size_t>> comp_rows(rows + cols);
  std::vector<std::vector<std::size_t>> comp_cols(rows + cols);
  for (std::size_t r = 0; r < rows; ++r) comp_rows[components.find(r)].push_back(r);
  for (std::size_t c = 0; c < cols; ++c) comp_cols[components.find(rows + c)].push_back(c);
  for (std::size_t root = 0; root < rows + cols; ++root) {
    if (comp_rows[root].empty() || comp_cols[root].empty()) continue;  // nothing allowed
    solve_component(costs, cols, max_cost, comp_rows[root], comp_cols[root], out);
  }
  return out;
}

}  // namespace cooperrisk::assignment
