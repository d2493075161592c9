// What MpiTeam::row_sums takes up the gather tree (tree_combine) from a run of consecutive ranks:
// the smallest dt_CFL, the ranks that failed with their outcome words, and the run's rows in a
// fluid::RowTree, which a join keeps to a few nodes (about 2 log2 NY) instead of a sum per row.
// As numbers, for a message: least, the count of numbers in `failed`, those (rank, word pairs in
// rank order), then the tree's nodes (RowTree::packed).
#pragma once

#include <vector>

#include "fluid/row_tree.hpp"

namespace thinfsi::fluid_parallel {

struct GatheredSums {
  static constexpr int kPerRow = 10;  // 4 totals, 2 changes, 4 outflows (Solver::finish_row_sums)

  double least = 0;
  std::vector<double> failed;
  thinfsi::fluid::RowTree rows{kPerRow};

  std::vector<double> packed() const;
  // The inverse; throws std::logic_error (a message between ranks is the code's own) naming
  // what does not fit.
  static GatheredSums unpacked(const std::vector<double>& numbers);
  // Adds `next`, the same of the run of ranks right after this one.
  void join(const GatheredSums& next);
};

// tree_combine's join of two packed runs.
void join_packed(std::vector<double>& to, const std::vector<double>& next);

}  // namespace thinfsi::fluid_parallel
