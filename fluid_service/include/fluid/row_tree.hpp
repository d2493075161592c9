// Sums over the grid's rows in one fixed pairwise tree, whoever holds the rows.
//
// Row j is leaf (0, j) of a tree of aligned blocks: node (m, k) holds the sum over rows
// [k 2^m, (k + 1) 2^m), made as node (m - 1, 2k) + node (m - 1, 2k + 1) and from nothing else.
// A RowTree holds the largest complete nodes of a run of consecutive rows. Rows are added in
// order (add_row), and two adjacent nodes that are siblings become their parent at once. Another
// tree of the rows that follow is added with append(). So the nodes' bits depend on the rows'
// values only, not on which process held which rows or in what order the trees were joined.
// The whole grid's rows leave one node per set bit of the row count, and sum() adds those
// left to right.
//
// Every process can thus send a few nodes (at most about 2 log2 ny) instead of a number per
// row, and the sum is the same bits on any process grid as on one process (Solver::totals(),
// last_relative_change(), last_boundary_outflow() add their rows this way). Pairwise addition
// also keeps the round-off of a sum of n rows at O(log n) rather than O(n) ulps.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

namespace thinfsi::fluid {

class RowTree {
 public:
  explicit RowTree(int width);  // numbers per row (each summed on its own)

  int width() const { return width_; }
  bool empty() const { return nodes_.empty(); }
  std::size_t nodes() const { return nodes_.size(); }
  // The rows [row_begin, row_end) the tree holds (both 0 when empty).
  std::int64_t row_begin() const;
  std::int64_t row_end() const;

  // Adds row j, the next row (row_end(), or any row when empty): `values` holds width numbers.
  void add_row(std::int64_t j, const double* values);
  // Adds the nodes of `following`, a tree of the rows from row_end() on, as if its rows had been
  // added one by one.
  void append(const RowTree& following);
  // The nodes' sums added left to right (width zeros when empty); on the tree of rows [0, ny),
  // the sum over the grid.
  std::vector<double> sum() const;

  // As numbers, for a message: per node its level, index and width sums.
  std::vector<double> packed() const;
  // The inverse, from n numbers at `data`; throws std::invalid_argument naming what is wrong.
  static RowTree unpacked(int width, const double* data, std::size_t n);

 private:
  struct Node {
    int level;
    std::int64_t index;
  };
  void push(Node node, const double* values);
  int width_;
  std::vector<Node> nodes_;
  std::vector<double> sums_;  // width per node
};

}  // namespace thinfsi::fluid
