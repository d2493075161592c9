// The whole-grid sums of a solver that keeps a block of columns (Solver::set_block), continued
// left to right across the blocks of the same rows, so that the block at the right side ends
// with the same bits as Solver::row_totals(), row_changes() and row_outflow() give on one
// process: each sum is the same chain of additions, handed from block to block.
//
// Per row, acc holds
//   [0, 4)   the totals of rho, rho u, rho v, rho E, added left to right;
//   [4, 8)   sum |rho^{n+1} - rho^n| over even and odd columns, sum rho^n over even and odd
//            columns (row_changes() keeps four chains of adds the same way);
//   [8, 12)  the boundary outflow so far. In a row that meets neither the bottom nor the top it
//            is the left side's flux F_{-1/2} (set by the leftmost block), and the rightmost
//            block makes (F_{nx-1/2} - F_{-1/2}) dy. In rows 0 and ny - 1 the leftmost block
//            starts it at (F_{nx-1/2} - F_{-1/2}) dy (the right side's flux comes to it first)
//            and every block adds its bottom (or top) faces' G dx in column order.
#include <omp.h>

#include <cmath>
#include <stdexcept>
#include <string>

#include "fluid/solver.hpp"

namespace thinfsi::fluid {

std::vector<double> Solver::right_edge_fluxes() const {
  std::vector<double> right(8, 0.0);
  if (edge_rows_.empty()) return right;
  for (int k = 0; k < 4; ++k) {
    right[std::size_t(k)] = edge_rows_[4 + std::size_t(k)];
    right[4 + std::size_t(k)] = edge_rows_[8 * std::size_t(grid_.ny - 1) + 4 + std::size_t(k)];
  }
  return right;
}

void Solver::continue_row_sums(std::vector<double>& acc, const std::vector<double>& right) const {
  const std::size_t rows = std::size_t(row_end_ - row_begin_);
  if (acc.size() != rows * kRowSums || right.size() != 8)
    throw std::invalid_argument("Solver::continue_row_sums: " + std::to_string(acc.size()) +
                                " running sums for " + std::to_string(rows) + " rows and " +
                                std::to_string(right.size()) + " right side fluxes; give " +
                                std::to_string(rows * kRowSums) + " and 8");
  const bool split = !edge_rows_.empty();  // else the outflow is boundary_rows_ already
  const double dx = grid_.dx, dy = grid_.dy;
  const int threads = options_.threads > 0 ? options_.threads : omp_get_max_threads();
#pragma omp parallel for num_threads(threads) schedule(static)
  for (int j = row_begin_; j < row_end_; ++j) {
    double* a = acc.data() + std::size_t(j - row_begin_) * kRowSums;
    const GlobalRow<const double> r = U_.row(0, j), mu = U_.row(1, j), mv = U_.row(2, j),
                                  E = U_.row(3, j), rho0 = U0_.row(0, j);
    for (int i = col_begin_; i < col_end_; ++i)
      a[0] += r[i], a[1] += mu[i], a[2] += mv[i], a[3] += E[i];
    for (int i = col_begin_; i < col_end_; ++i)
      a[4 + (i & 1)] += std::abs(r[i] - rho0[i]), a[6 + (i & 1)] += rho0[i];
    double* out = a + 8;
    if (!split) {
      for (int k = 0; k < 4; ++k)
        out[k] = boundary_rows_[4 * std::size_t(j) + std::size_t(k)];
      continue;
    }
    const double* edge = edge_rows_.data() + 8 * std::size_t(j);
    const bool bottom = j == 0, top = j == grid_.ny - 1;
    if (col_begin_ == 0)
      for (int k = 0; k < 4; ++k)
        out[k] = bottom || top ? (right[std::size_t(top ? 4 + k : k)] - edge[k]) * dy : edge[k];
    for (int k = 0; k < 4; ++k) {
      for (int i = col_begin_; bottom && i < col_end_; ++i)
        out[k] -= bottom_faces_[4 * std::size_t(i) + std::size_t(k)] * dx;
      for (int i = col_begin_; top && i < col_end_; ++i)
        out[k] += top_faces_[4 * std::size_t(i) + std::size_t(k)] * dx;
    }
  }
}

std::vector<double> Solver::finish_row_sums(const std::vector<double>& acc) const {
  const bool split = !edge_rows_.empty();
  std::vector<double> rows;
  rows.reserve(acc.size() / kRowSums * 10);
  for (std::size_t r = 0; r * kRowSums < acc.size(); ++r) {
    const double* a = acc.data() + r * kRowSums;
    const int j = row_begin_ + int(r);
    rows.insert(rows.end(), {a[0], a[1], a[2], a[3], a[4] + a[5], a[6] + a[7]});
    const double* edge = split ? edge_rows_.data() + 8 * std::size_t(j) : nullptr;
    for (int k = 0; k < 4; ++k) {
      const bool middle = split && j != 0 && j != grid_.ny - 1;
      rows.push_back(middle ? (edge[4 + k] - a[8 + k]) * grid_.dy : a[8 + k]);
    }
  }
  return rows;
}

}  // namespace thinfsi::fluid
